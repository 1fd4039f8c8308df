// report.html in a real browser: headless Chromium (the Debian package chromium, installed by .ci/install;
// these tests install nothing; without it they are reported as skipped, and fail under CI=true). The page must render the tables and
// figures (probed in a screenshot), make no network request (Chromium's own net log), print no console
// message, link only to data:, #anchors and the run's own files, and play its video (the duration read by
// a probe in a copy of the page).
#include <cairo.h>

#include <regex>
#include <set>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "gl_support.hpp"
#include "report_support.hpp"
#include "support.hpp"

using namespace equibal;
namespace fs = std::filesystem;
using equibal::test::paper_run;
using equibal::test::read_bytes;
using equibal::test::ScratchFolder;

namespace {

// Ends the test (skipped, or failed under CI=true) where chromium is not installed.
#define REQUIRE_CHROMIUM()                                                                                  \
    do {                                                                                                    \
        if (!test::on_path("chromium"))                                                                     \
            EQUIBAL_SKIP("chromium is not installed: bash .ci/install installs it (Debian package chromium)"); \
    } while (false)

struct BrowserRun {
    int exit_code = 0;
    std::string out, err;
    std::vector<std::string> page_requests;     // URLs the page asked for (not data:, not file:)
    std::vector<std::string> console_messages;  // anything the page logged
};

// The requests made for a page (their network isolation key is the file:// page's) other than data: and
// file: URLs, from Chromium's net log. Chromium's own background requests have other keys.
std::vector<std::string> page_requests(const std::string& netlog_text) {
    std::vector<std::string> urls;
    const nlohmann::json log = nlohmann::json::parse(netlog_text, nullptr, false);
    if (log.is_discarded()) return {"<the net log does not parse>"};
    int start_job = -1;
    for (const auto& [name, id] : log["constants"]["logEventTypes"].items())
        if (name == "URL_REQUEST_START_JOB") start_job = id.get<int>();
    for (const auto& event : log["events"]) {
        if (event.value("type", -2) != start_job || !event.contains("params")) continue;
        const auto& p = event["params"];
        const std::string url = p.value("url", ""), key = p.value("network_isolation_key", "");
        if (url.empty() || key.find("file://") == std::string::npos) continue;
        if (url.rfind("data:", 0) == 0 || url.rfind("file:", 0) == 0) continue;
        urls.push_back(url);
    }
    return urls;
}

// Headless Chromium on `page` with the flags the issue names, a fresh profile, no name resolution (so no
// request can leave the machine even if the page made one), logging to stderr and a net log.
BrowserRun chromium(const ScratchFolder& folder, const fs::path& page, const std::string& action) {
    const fs::path netlog = folder.path() / "net.json", profile = folder.path() / "profile";
    const std::string command =
        "chromium --headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run "
        "--disable-extensions --disable-component-update --disable-sync --hide-scrollbars --disable-dev-shm-usage "
        "--host-resolver-rules='MAP * ~NOTFOUND' --user-data-dir='" +
        profile.string() +
        "' --enable-logging=stderr --v=0 "
        "--log-net-log='" +
        netlog.string() + "' --virtual-time-budget=8000 " + action + " 'file://" + page.string() + "'";
    const test::ProgramRun r = folder.shell("timeout 120 " + command);
    BrowserRun b{r.exit_code, r.out, r.err, page_requests(read_bytes(netlog)), {}};
    std::istringstream lines(r.err);
    for (std::string line; std::getline(lines, line);)
        if (line.find(":CONSOLE") != std::string::npos) b.console_messages.push_back(line);
    return b;
}

struct Rgb {
    int r, g, b;
};

// Pixels of `png` within `tolerance` of `colour` in every channel.
long pixels_near(cairo_surface_t* image, Rgb colour, int tolerance) {
    const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
    const int stride = cairo_image_surface_get_stride(image);
    const unsigned char* data = cairo_image_surface_get_data(image);
    long n = 0;
    for (int y = 0; y < h; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
        for (int x = 0; x < w; ++x) {
            const int r = (row[x] >> 16) & 0xFF, g = (row[x] >> 8) & 0xFF, b = row[x] & 0xFF;
            if (std::abs(r - colour.r) <= tolerance && std::abs(g - colour.g) <= tolerance &&
                std::abs(b - colour.b) <= tolerance)
                ++n;
        }
    }
    return n;
}

}  // namespace

TEST_CASE("report.html links to nothing but data:, #anchors and the run's own files", "[browser][report]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);  // paper_run() animates
    REQUIRE(paper_run().result.exit_code == 0);
    const std::string html = read_bytes(paper_run().out() / "report.html");
    REQUIRE(html.size() > 100'000);
    const std::set<std::string> own = {"results.json", "curves.csv", "pareto.csv"};
    // Every attribute that can load or link something, and every CSS url(), scanned by hand (the page is
    // megabytes: too long for std::regex's recursion).
    auto allowed = [&](const std::string& target) {
        return target.rfind("data:", 0) == 0 || target.rfind("#", 0) == 0 || own.count(target) == 1;
    };
    int checked = 0;
    for (const std::string attribute : {" src=\"", " href=\"", " poster=\"", ":href=\"", " srcset=\"", " action=\""}) {
        for (std::size_t at = html.find(attribute); at != std::string::npos; at = html.find(attribute, at + 1)) {
            const std::size_t begin = at + attribute.size(), end = html.find('"', begin);
            REQUIRE(end != std::string::npos);
            const std::string target = html.substr(begin, end - begin);
            INFO(attribute << target.substr(0, 60));
            CHECK(allowed(target));
            ++checked;
        }
    }
    CHECK(checked > 20);
    for (std::size_t at = html.find("url("); at != std::string::npos; at = html.find("url(", at + 1)) {
        std::size_t begin = at + 4;
        while (begin < html.size() && (html[begin] == ' ' || html[begin] == '"' || html[begin] == '\'')) ++begin;
        const std::string target = html.substr(begin, 5);
        INFO("url(" << target);
        CHECK((target.rfind("data:", 0) == 0 || target.rfind("#", 0) == 0));
    }
    CHECK(html.find("<script") == std::string::npos);
    CHECK(html.find("@import") == std::string::npos);
    CHECK(html.find("<link") == std::string::npos);
    CHECK(html.find("<iframe") == std::string::npos);
}

TEST_CASE("report.html in headless Chromium: tables and figures shown, no request, no console message",
          "[browser][report]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);  // paper_run() animates
    REQUIRE_CHROMIUM();
    REQUIRE(paper_run().result.exit_code == 0);
    ScratchFolder folder("browser");
    const fs::path shot = folder.path() / "shot.png";
    const BrowserRun b = chromium(folder, paper_run().out() / "report.html",
                                  "--window-size=1280,7000 --screenshot='" + shot.string() + "'");
    INFO(b.err);
    REQUIRE(fs::exists(shot));
    CHECK(b.page_requests.empty());
    for (const std::string& r : b.page_requests) INFO("request: " << r);
    CHECK(b.console_messages.empty());
    for (const std::string& m : b.console_messages) INFO("console: " << m);

    const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> image(
        cairo_image_surface_create_from_png(shot.string().c_str()), &cairo_surface_destroy);
    REQUIRE(cairo_surface_status(image.get()) == CAIRO_STATUS_SUCCESS);
    CHECK(cairo_image_surface_get_width(image.get()) == 1280);
    // The figures' two designs (Okabe-Ito blue and vermillion, style.hpp), the highlighted table rows
    // (--mark), the text, and a page that is mostly paper.
    const long blue = pixels_near(image.get(), {0, 114, 178}, 30),
               vermillion = pixels_near(image.get(), {213, 94, 0}, 30);
    const long marked = pixels_near(image.get(), {255, 243, 196}, 4), ink = pixels_near(image.get(), {17, 17, 17}, 40);
    const long white = pixels_near(image.get(), {255, 255, 255}, 2);
    const long all = 1280L * cairo_image_surface_get_height(image.get());
    // (1 pt curves, anti-aliased: only their cores match; the blue edge of the highlights box is ~500 pixels)
    CHECK(blue > 3'000);
    CHECK(vermillion > 1'500);
    CHECK(marked > 5'000);  // Table 2's row of r1 and Table 4's row of this nu
    CHECK(ink > 100'000);
    CHECK(white > all / 2);
}

TEST_CASE("report.html: the video plays in Chromium and lasts one turn", "[browser][report]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);  // paper_run() animates
    REQUIRE_CHROMIUM();
    REQUIRE(paper_run().result.exit_code == 0);
    ScratchFolder folder("browser-video");
    // A copy of the page with a probe that writes the video's duration into the DOM (the report itself has
    // no script, and its policy refuses one: the copy allows inline scripts).
    std::string html = read_bytes(paper_run().out() / "report.html");
    REQUIRE(html.find("<video") != std::string::npos);
    const std::string policy = "default-src 'none';";
    REQUIRE(html.find(policy) != std::string::npos);
    html.replace(html.find(policy), policy.size(), "default-src 'none'; script-src 'unsafe-inline';");
    const std::string probe =
        "<script>const v = document.querySelector('video');"
        "const put = t => document.body.setAttribute('data-probe', t);"
        "v.addEventListener('loadedmetadata', () => put('duration=' + v.duration + ' width=' + v.videoWidth));"
        "v.addEventListener('error', () => put('error=' + (v.error && v.error.code)));"
        "if (v.readyState >= 1) put('duration=' + v.duration + ' width=' + v.videoWidth);</script>";
    html.replace(html.rfind("</body>"), 7, probe + "</body>");
    const fs::path page = folder.path() / "probe.html";
    test::write_bytes(page, html);
    const BrowserRun b = chromium(folder, page, "--dump-dom");
    std::smatch m;
    INFO(b.out.substr(0, 200) << "\n" << b.err);
    REQUIRE(std::regex_search(b.out, m, std::regex(R"re(data-probe="duration=([0-9.]+) width=([0-9]+)")re")));
    CHECK(std::stod(m[1]) == Approx(72.0 / 24.0).margin(0.05));  // 72 frames at 24 fps: one turn
    CHECK(std::stoi(m[2]) == 1280);
    CHECK(b.page_requests.empty());
}

TEST_CASE("the browser checks see a request and a console message when a page makes them", "[browser]") {
    REQUIRE_CHROMIUM();
    ScratchFolder folder("browser-control");
    const fs::path page = folder.path() / "control.html";
    test::write_bytes(page,
                      "<!DOCTYPE html><html><body><img src=\"http://example.invalid/x.png\">"
                      "<script>console.error('boom');</script></body></html>");
    const BrowserRun b = chromium(folder, page, "--dump-dom");
    REQUIRE(b.page_requests.size() == 1);
    CHECK(b.page_requests[0] == "http://example.invalid/x.png");
    REQUIRE(b.console_messages.size() == 1);
    CHECK(b.console_messages[0].find("boom") != std::string::npos);
}

// Fig. 3 at a phone's width (390 CSS px, an iPhone's) and at a laptop's, measured by the page's own layout:
// the report in an iframe of that width (headless Chromium's window is never narrower than 500 px; the
// iframe's media queries see its own width), and a probe in the parent page that finds which of Fig. 3's
// SVGs are shown and how many CSS px a point of each is drawn at. Their 7 pt tick labels' digits are 0.644
// em tall (Latin Modern), so 7 x 0.644 x (px per pt) must be 8 px or more on the phone; the page itself
// must not scroll sideways (only a panel may).
namespace {
struct Fig3Layout {
    int shown = 0;          // Fig. 3's SVGs displayed
    double digit_px = 0;    // the smallest of their tick digits' height [CSS px]
    double page_width = 0;  // the report's scroll width [CSS px]
    double viewport = 0;    // the report's window width [CSS px]
};

Fig3Layout fig3_layout(int width) {
    ScratchFolder folder("browser-phone");
    const fs::path report = paper_run().out() / "report.html";
    const std::string probe =
        "<!DOCTYPE html><html><body style=\"margin:0\"><iframe id=\"f\" src=\"file://" + report.string() +
        "\" style=\"border:0; width:" + std::to_string(width) + "px; height:3000px\"></iframe><script>"
        "f.addEventListener('load', () => { const d = f.contentDocument, w = f.contentWindow;"
        "let shown = 0, digit = 1e9;"
        "for (const svg of d.querySelectorAll('#fig-fig3 svg')) {"
        "  const r = svg.getBoundingClientRect();"
        "  if (r.width === 0) continue;"
        "  shown++; digit = Math.min(digit, 7 * 0.644 * r.width / svg.viewBox.baseVal.width); }"
        "document.body.setAttribute('data-probe', 'shown=' + shown + ' digit=' + digit + ' page=' +"
        "  d.documentElement.scrollWidth + ' viewport=' + w.innerWidth);});</script></body></html>";
    const fs::path page = folder.path() / "probe.html";
    test::write_bytes(page, probe);
    const BrowserRun b = chromium(folder, page, "--allow-file-access-from-files --window-size=1400,3000 --dump-dom");
    std::smatch m;
    INFO(b.out.substr(0, 400) << "\n" << b.err.substr(0, 2000));
    REQUIRE(std::regex_search(
        b.out, m, std::regex(R"re(data-probe="shown=([0-9]+) digit=([0-9.e+]+) page=([0-9.]+) viewport=([0-9.]+)")re")));
    return {std::stoi(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}
}  // namespace

TEST_CASE("report.html at 390 px: Fig. 3's panels stacked, their tick labels 8 px tall", "[browser][report]") {
    EQUIBAL_REQUIRE_GL(render::gl::Backend::automatic);  // paper_run() animates
    REQUIRE_CHROMIUM();
    REQUIRE(paper_run().result.exit_code == 0);
    const Fig3Layout phone = fig3_layout(390);
    INFO("phone: " << phone.shown << " shown, digits " << phone.digit_px << " px, page " << phone.page_width << " of "
                   << phone.viewport);
    CHECK(phone.viewport == 390);
    CHECK(phone.shown == 3);  // the three panels, not the row
    CHECK(phone.digit_px >= 8.0);
    CHECK(phone.page_width <= phone.viewport);
    // On a laptop the row as before, scaled to the column (928 px of 493 pt: its digits 8.5 px tall).
    const Fig3Layout laptop = fig3_layout(1280);
    INFO("laptop: " << laptop.shown << " shown, digits " << laptop.digit_px << " px");
    CHECK(laptop.viewport == 1280);
    CHECK(laptop.shown == 1);
    CHECK(laptop.digit_px >= 6.0);
    CHECK(laptop.page_width <= laptop.viewport);
}
