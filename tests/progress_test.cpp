// The progress bar: its line, and silence when disabled.
#include "bifctl/io/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace bifctl {
namespace {

TEST(ProgressBar, FormatShowsFractionCountAndTimeLeft) {
  EXPECT_EQ(ProgressBar::Format("basin", 50, 100, 2.0, 10),
            "basin [#####     ]  50% 50/100  2.0 s, 2.0 s left");
  EXPECT_EQ(ProgressBar::Format("basin", 100, 100, 4.0, 4), "basin [####] 100% 100/100  4.0 s");
}

TEST(ProgressBar, DrawsOnlyWhenEnabled) {
  std::ostringstream quiet;
  {
    ProgressBar bar(quiet, "x", 10, false);
    bar.Update(5);
    bar.Finish();
  }
  EXPECT_EQ(quiet.str(), "");
  std::ostringstream shown;
  {
    ProgressBar bar(shown, "x", 10, true);
    bar.Update(5);
    bar.Finish();
  }
  EXPECT_NE(shown.str().find("\rx ["), std::string::npos);
  EXPECT_NE(shown.str().find("100% 10/10"), std::string::npos);
  EXPECT_EQ(shown.str().back(), '\n');
}

}  // namespace
}  // namespace bifctl
