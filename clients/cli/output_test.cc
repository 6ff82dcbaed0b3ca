#include "clients/cli/output.h"

#include <sstream>

#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

TEST(TableTest, PadsByCharactersNotBytes) {
  Table t({"ID", "LABEL", "CONCEPT"});
  t.Add({"r1", "Küche", "Room"});
  t.Add({"r2", "Bad", "Room"});
  std::ostringstream out;
  t.Print(out);
  EXPECT_EQ(out.str(),
            "ID  LABEL  CONCEPT\n"
            "r1  Küche  Room\n"
            "r2  Bad    Room\n");
}

}  // namespace
}  // namespace qstrr::cli
