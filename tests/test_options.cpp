// Issue 14: one strict parser for every option of every command. The unit tests pin each parser against
// hand-picked cases; the fuzz-style test generates values (digits, signs, spaces, hex, exponents, huge
// numbers, separators, empty) for every option of every command, parses the command line in-process and
// compares the outcome with an independent oracle written from the grammar (options.hpp): accepted exactly
// when the oracle accepts, with the oracle's value, and otherwise one line naming the option.
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "io/mechanism_file.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using equibal::cli::CommandLine;
using equibal::io::InputError;

namespace {

CommandLine parse(const std::vector<std::string>& args) {
    std::vector<const char*> argv = {"equibal"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    return equibal::cli::parse_command_line(static_cast<int>(argv.size()), argv.data());
}

// The oracle: a non-negative decimal integer without sign, space or leading zero, and its value if it has
// at most 18 digits (enough for every limit here; longer ones are above every limit).
std::optional<long double> oracle_integer(const std::string& text) {
    static const std::regex grammar("0|[1-9][0-9]*");
    if (!std::regex_match(text, grammar)) return std::nullopt;
    return text.size() > 18 ? 1e30L : static_cast<long double>(std::stoull(text));
}

std::optional<double> oracle_number(const std::string& text) {
    static const std::regex grammar("([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?");
    if (!std::regex_match(text, grammar)) return std::nullopt;
    return std::strtod(text.c_str(), nullptr);  // inf for 1e999: outside every range
}

// Values a hostile or careless user gives.
std::string generated_value(std::mt19937& random) {
    static const std::vector<std::string> pieces = {
        "0",  "1",  "2",  "3",   "7",    "9",      "12",         "24",          "72",        "101",
        "120", "360", "361", "2400", "3600", "4294967296", "4294968576", "99999999999", "18446744073709551617",
        "-",  "+",  " ",  "\t",  "x",    "X",      ".",          "e",           "E",         "e-3",
        "0x", "ff", "inf", "nan", "1e999", ",",    "k",          "MB",          "GiB",       "\xc2\x9b"};
    std::uniform_int_distribution<int> count(0, 4);
    std::uniform_int_distribution<std::size_t> pick(0, pieces.size() - 1);
    std::string value;
    for (int n = count(random); n > 0; --n) value += pieces[pick(random)];
    return value;
}

void check_one_line_naming(const InputError& e, const std::string& option) {
    const std::string message = e.what();
    CHECK(message.find('\n') == std::string::npos);
    CHECK_THAT(message, StartsWith(option + ":"));
}

}  // namespace

TEST_CASE("integers are decimal digits in full, range-checked with the limits in the message", "[cli][options]") {
    using equibal::cli::parse_integer;
    CHECK(parse_integer("--frames", "72", 2, 3600) == 72);
    CHECK(parse_integer("--frames", "0", 0, 3600) == 0);
    for (const char* bad : {"", " 72", "72 ", "+72", "-72", "072", "0x48", "72.0", "7e1", "٧٢", "72x"})
        CHECK_THROWS_WITH(parse_integer("--frames", bad, 2, 3600), StartsWith("--frames: must"));
    // 2^32 + 72 wrapped to 72 before issue 14; every value keeps its digits in the message.
    CHECK_THROWS_WITH(parse_integer("--frames", "4294967368", 2, 3600),
                      Contains("[2, 3600]") && Contains("got 4294967368"));
    CHECK_THROWS_WITH(parse_integer("--frames", "184467440737095516160", 2, 3600), Contains("184467440737095516160"));
    CHECK_THROWS_WITH(parse_integer("--frames", "", 2, 3600), Contains("empty"));
}

TEST_CASE("numbers, sizes and resolutions are strict too", "[cli][options]") {
    using namespace equibal::cli;
    CHECK(parse_number("--nu", "0.5", 0, 1) == 0.5);
    CHECK(parse_number("--nu", ".5", 0, 1) == 0.5);
    CHECK(parse_number("--nu", "5e-1", 0, 1) == 0.5);
    CHECK(parse_number("--fps", "100.5", 1, 120) == 100.5);
    for (const char* bad : {"", " 0.5", "0.5 ", "+0.5", "-0", "0x1p-1", "inf", "nan", "1e", ".", "0.5.1", "1,5"})
        CHECK_THROWS_WITH(parse_number("--nu", bad, 0, 1), StartsWith("--nu: must"));
    CHECK_THROWS_WITH(parse_number("--fps", "1e999", 1, 120), Contains("[1, 120]"));

    CHECK(parse_size("--max-output", "2GB", 1'000'000, 100'000'000'000'000) == 2'000'000'000);
    CHECK(parse_size("--max-output", "1.5G", 1'000'000, 100'000'000'000'000) == 1'500'000'000);
    CHECK(parse_size("--max-output", "1GiB", 1'000'000, 100'000'000'000'000) == 1'073'741'824);
    CHECK(parse_size("--max-output", "5000000", 1'000'000, 100'000'000'000'000) == 5'000'000);
    for (const char* bad : {"", "2 GB", "-2GB", "2gb", "2XB", "0x10", "1e9", "GB", "02GB", "1k"})
        CHECK_THROWS_WITH(parse_size("--max-output", bad, 1'000'000, 100'000'000'000'000), StartsWith("--max-output: must"));

    const Resolution r = parse_resolution("--resolution", "1280x720", 64, 7680, 4320, true);
    CHECK((r.width == 1280 && r.height == 720));
    for (const char* bad : {"4294968576x720", "-4294966016x720", "1280x4294968016", " 1280x720", "+1280x720",
                            "01280x720", "1280x720 ", "1280X720", "1280x", "x720", "1280x720x2", "1281x720"})
        CHECK_THROWS_WITH(parse_resolution("--resolution", bad, 64, 7680, 4320, true), StartsWith("--resolution: "));
    CHECK_THROWS_WITH(parse_resolution("--resolution", "99999999999x2", 64, 7680, 4320, true),
                      Contains("got 99999999999x2"));
}

TEST_CASE("the command line refuses empty arguments and bad values of every command before any work",
          "[cli][options]") {
    for (const std::vector<std::string>& args :
         std::vector<std::vector<std::string>>{{"animate", ""},
                                               {"animate", "--nu", ""},
                                               {"animate", "--out", ""},
                                               {"plot", "--pose", ""},
                                               {"run", "--max-output", ""},
                                               {"animate", "--fps", "0x18"},
                                               {"animate", "--resolution", "7680x64", "--gif-width", "640"},
                                               {"plot", "--dpi", "4294967596"},
                                               {"sweep", "--nu-steps", "+11"},
                                               {"solve", "--states", " 361"}}) {
        INFO(fmt::format("{}", fmt::join(args, " ")));
        CHECK_THROWS_AS(parse(args), InputError);
    }
    // The defaults, and the GIF of flat frames kept at least 64 px high (7680x64 gave a 640x5 GIF).
    const CommandLine animate = parse({"animate"});
    CHECK(animate.command == CommandLine::Command::animate);
    CHECK((animate.animate.frames == 72 && animate.animate.width == 1280 && animate.animate.gif_width == 640));
    CHECK(animate.animate.max_output == equibal::cli::kDefaultMaxOutput);
    CHECK(parse({"animate", "--resolution", "7680x64"}).animate.gif_width == 7680);
    CHECK(parse({"animate", "--resolution", "320x180"}).animate.gif_width == 320);
    CHECK(parse({"run", "--max-output", "500MB"}).run.max_output == 500'000'000);
}

// The message of the InputError that `args` gives, or "accepted".
std::string refusal(const std::vector<std::string>& args) {
    try {
        (void)parse(args);
    } catch (const InputError& e) {
        return e.what();
    }
    return "accepted";
}

TEST_CASE("a flag given a value and an unknown subcommand are refused, naming them", "[cli][options]") {
    // Issue 21: `run --frames=3` wrote 72 frames; `--quiet=0` was quiet off.
    const std::string frames = refusal({"run", "--frames=3"});
    CHECK_THAT(frames, StartsWith("--frames is a flag and takes no value") && Contains("animate --frames N"));
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"run", "--frames=0"}, {"run", "--quiet=0"}, {"run", "--no-animation=false"}, {"animate", "--quiet=1"}}) {
        INFO(fmt::format("{}", fmt::join(args, " ")));
        CHECK_THAT(refusal(args), Contains(" is a flag and takes no value"));
    }
    CHECK(refusal({"run", "--quiet=0"}).find("--quiet") == 0);
    // The flags alone, and animate's --frames, which takes the count, in either spelling.
    CHECK(parse({"run", "--frames", "--quiet"}).run.frames);
    CHECK(parse({"animate", "--frames=3"}).animate.frames == 3);
    CHECK(parse({"animate", "--frames", "3"}).animate.frames == 3);

    // Issue 21: "A subcommand is required" for `equibal bogus`.
    const std::string bogus = refusal({"bogus"});
    CHECK_THAT(bogus, StartsWith("unknown subcommand \"bogus\"") && Contains("run, solve, sweep, plot, animate"));
    CHECK_THAT(refusal({"slove", "examples/paper.toml"}), StartsWith("unknown subcommand \"slove\""));
    const std::string escape = refusal({"\x1b[31m"});
    CHECK_THAT(escape, StartsWith("unknown subcommand"));
    CHECK(escape.find('\x1b') == std::string::npos);  // escaped: a terminal shows it, does not obey it
    CHECK(refusal({}).find("subcommand") != std::string::npos);
    for (const std::string& message : {frames, bogus}) CHECK(message.find('\n') == std::string::npos);
}

TEST_CASE("fuzz: generated values for every option of every command are parsed exactly as the grammar says",
          "[cli][options][fuzz]") {
    enum class Kind { integer, number };
    struct Case {
        std::string command, option;
        Kind kind;
        double min, max;
        std::function<double(const CommandLine&)> value;
    };
    using C = CommandLine;
    const int max_states = equibal::io::kMaxStates, max_nu_steps = equibal::io::kMaxNuSteps;
    const std::vector<Case> cases = {
        {"run", "--nu", Kind::number, 0, 1, [](const C& c) { return *c.run.nu; }},
        {"run", "--states", Kind::integer, 3, double(max_states), [](const C& c) { return *c.run.states; }},
        {"run", "--nu-steps", Kind::integer, 2, double(max_nu_steps), [](const C& c) { return c.run.nu_steps; }},
        {"solve", "--nu", Kind::number, 0, 1, [](const C& c) { return *c.solve.nu; }},
        {"solve", "--states", Kind::integer, 3, double(max_states), [](const C& c) { return *c.solve.states; }},
        {"sweep", "--nu-steps", Kind::integer, 2, double(max_nu_steps), [](const C& c) { return c.sweep.nu_steps; }},
        {"sweep", "--states", Kind::integer, 3, double(max_states), [](const C& c) { return *c.sweep.states; }},
        {"plot", "--dpi", Kind::integer, 36, 2400, [](const C& c) { return c.plot.dpi; }},
        {"plot", "--pose", Kind::number, 0, 360, [](const C& c) { return c.plot.pose_deg; }},
        {"animate", "--nu", Kind::number, 0, 1, [](const C& c) { return *c.animate.nu; }},
        {"animate", "--states", Kind::integer, 3, double(max_states), [](const C& c) { return *c.animate.states; }},
        {"animate", "--frames", Kind::integer, 2, 3600, [](const C& c) { return c.animate.frames; }},
        {"animate", "--fps", Kind::number, 1, 120, [](const C& c) { return c.animate.fps; }},
        // At the default 1280x720 the GIF must be 16 px high: round(720 w / 1280) >= 16 from w = 29 on.
        {"animate", "--gif-width", Kind::integer, 29, 1280, [](const C& c) { return c.animate.gif_width; }},
    };
    std::mt19937 random(14);
    int accepted = 0, refused = 0;
    for (const Case& c : cases) {
        for (int trial = 0; trial < 400; ++trial) {
            // Half the trials a plain value near the limits, so that acceptance is exercised too.
            std::string value = generated_value(random);
            if (trial % 2 == 0) {
                std::uniform_real_distribution<double> near(c.min - 2, c.max + 2);
                const double v = std::max(0.0, near(random));
                value = c.kind == Kind::integer ? std::to_string(static_cast<long long>(v)) : fmt::format("{}", v);
            }
            INFO(c.command << " " << c.option << " \"" << value << "\"");
            std::optional<long double> expected;
            if (c.kind == Kind::integer) {
                expected = oracle_integer(value);
            } else if (const std::optional<double> n = oracle_number(value)) {
                expected = *n;
            }
            const bool in_range = expected && std::isfinite(static_cast<double>(*expected)) && *expected >= c.min &&
                                  *expected <= c.max;
            try {
                const CommandLine parsed = parse({c.command, c.option, value});
                CHECK(in_range);
                if (in_range) CHECK(c.value(parsed) == Approx(static_cast<double>(*expected)).epsilon(1e-15));
                ++accepted;
            } catch (const InputError& e) {
                CHECK_FALSE(in_range);
                check_one_line_naming(e, c.option);
                ++refused;
            }
        }
    }
    // Resolutions: two generated sides.
    for (int trial = 0; trial < 600; ++trial) {
        const std::string w = trial % 3 == 0 ? std::to_string(64 + 2 * (trial % 50)) : generated_value(random);
        const std::string h = trial % 3 == 0 ? std::to_string(64 + 2 * (trial % 40)) : generated_value(random);
        const std::string value = w + "x" + h;
        INFO("--resolution \"" << value << "\"");
        const auto ow = oracle_integer(w), oh = oracle_integer(h);
        const bool ok = ow && oh && *ow >= 64 && *ow <= 7680 && *oh >= 64 && *oh <= 4320 &&
                        static_cast<long long>(*ow) % 2 == 0 && static_cast<long long>(*oh) % 2 == 0;
        try {
            const CommandLine parsed = parse({"animate", "--resolution", value, "--gif-width", "16"});
            CHECK(ok);
            if (ok) CHECK((parsed.animate.width == static_cast<int>(*ow) && parsed.animate.height == static_cast<int>(*oh)));
        } catch (const InputError& e) {
            // A valid resolution can still be refused for its GIF (16 px wide must be 16 px high at least):
            // then the message names --gif-width.
            const std::string message = e.what();
            CHECK(message.find('\n') == std::string::npos);
            if (ok)
                CHECK_THAT(message, StartsWith("--gif-width:"));
            else
                CHECK_THAT(message, StartsWith("--resolution:"));
        }
    }
    CHECK(accepted > 1000);
    CHECK(refused > 1000);
}
