// The size a sweep is estimated to write (cli/estimate.hpp) against what `equibal sweep` writes, and the
// estimate's time linear in the steps at any number of states, as the sweep is (issue 21: 1001 steps were
// estimated at 450 kB and wrote 1.84 MB).
#include <cstdint>
#include <filesystem>

#include <catch2/catch.hpp>

#include "cli/estimate.hpp"
#include "report_support.hpp"

namespace fs = std::filesystem;

TEST_CASE("estimate: a sweep's bytes within a factor of 2 of what it writes, its time linear in the steps",
          "[cli][estimate]") {
    const equibal::test::ScratchFolder folder("estimate");
    for (const int steps : {11, 101, 1001}) {
        INFO(steps << " steps");
        const auto run = folder.equibal("sweep '" EQUIBAL_SOURCE_DIR "/examples/four_bar.toml' --nu-steps " +
                                        std::to_string(steps) + " --out s" + std::to_string(steps));
        REQUIRE(run.exit_code == 0);
        std::uintmax_t written = 0;
        for (const fs::directory_entry& f : fs::directory_iterator(folder.path() / ("s" + std::to_string(steps))))
            written += f.file_size();
        const double estimated = equibal::cli::estimate_sweep(361, steps).bytes;
        CHECK(estimated <= 2.0 * static_cast<double>(written));
        CHECK(estimated >= 0.5 * static_cast<double>(written));
    }
    // Each value of nu costs the same at any number of states: ten times the steps, ten times the work.
    for (const int states : {361, 100000}) {
        INFO(states << " states");
        const double setup = equibal::cli::estimate_sweep(states, 0).seconds;
        CHECK(equibal::cli::estimate_sweep(states, 1001).seconds - setup ==
              Approx(10.0 * (equibal::cli::estimate_sweep(states, 101).seconds - setup)).epsilon(0.02));
    }
}
