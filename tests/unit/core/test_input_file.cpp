// Bounded reading of input files (core/input_file) and the escaping of
// user text for messages (core/printable).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/printable.hpp"
#include "temp_dir.hpp"

namespace mpsoil {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Printable, EscapesControlCharactersAndKeepsUtf8) {
  EXPECT_EQ(printable("plain name"), "plain name");
  EXPECT_EQ(printable("bad\x1b[31mred"), "bad\\x1b[31mred");
  EXPECT_EQ(printable(std::string("nul\0here", 8)), "nul\\x00here");
  EXPECT_EQ(printable("Böden μm"), "Böden μm");
  EXPECT_EQ(printable("\xc2\x9b"), "\\xc2\\x9b");  // U+009B, the 8-bit CSI: a C1 control
  EXPECT_EQ(printable("\xff\xfe"), "\\xff\\xfe");  // not UTF-8
  EXPECT_EQ(printable("abcdefgh", 3), "abc...");
  EXPECT_EQ(terminal_safe("line one\nline\ttwo\x07"), "line one\nline\ttwo\\x07");
}

TEST(InputFile, ReadsARegularFileWhole) {
  testing::TempDir dir;
  std::ofstream(dir / "a.toml") << "[simulation]\n";
  EXPECT_EQ(read_input_file(dir / "a.toml", InputKind::Scenario), "[simulation]\n");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  testing::TempDir dir;
  EXPECT_NE(message_of([&] { read_input_file(dir.path(), InputKind::Scenario); }).find("is a folder"),
            std::string::npos);
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  // Would block for ever if it were opened for reading without a writer.
  EXPECT_NE(message_of([&] { read_input_file(dir / "pipe", InputKind::Curve); }).find("named pipe (FIFO)"),
            std::string::npos);
  EXPECT_NE(message_of([&] { read_input_file("/dev/zero", InputKind::Mesh); }).find("character device"),
            std::string::npos);
  EXPECT_NE(message_of([&] { read_input_file(dir / "missing", InputKind::Mesh); }).find("does not exist"),
            std::string::npos);
}

TEST(InputFile, RefusesAFileOverItsKindsLimitAndTheLimitCanBeRaised) {
  testing::TempDir dir;
  std::ofstream(dir / "big.csv") << std::string(5000, '1');
  const std::uintmax_t before = input_limit(InputKind::Curve);
  set_input_limit_from_text("curve=4KiB");
  EXPECT_EQ(input_limit(InputKind::Curve), 4096u);
  const std::string m = message_of([&] { read_input_file(dir / "big.csv", InputKind::Curve); });
  EXPECT_NE(m.find("has 5000 bytes, more than the limit of 4 KiB"), std::string::npos) << m;
  EXPECT_NE(m.find("--input-limit curve=SIZE"), std::string::npos) << m;
  set_input_limit_from_text("curve=1MiB");
  EXPECT_EQ(read_input_file(dir / "big.csv", InputKind::Curve).size(), 5000u);
  set_input_limit(InputKind::Curve, before);
}

TEST(InputFile, LimitAssignmentsAreChecked) {
  EXPECT_NE(message_of([] { set_input_limit_from_text("mesh"); }).find("no '='"), std::string::npos);
  EXPECT_NE(message_of([] { set_input_limit_from_text("meshes=1GiB"); }).find("unknown kind 'meshes'"),
            std::string::npos);
  EXPECT_NE(message_of([] { set_input_limit_from_text("mesh=1TB"); }).find("unknown size unit 'TB'"),
            std::string::npos);
  EXPECT_NE(message_of([] { set_input_limit_from_text("mesh=0"); }).find("positive"), std::string::npos);
}

}  // namespace
}  // namespace mpsoil
