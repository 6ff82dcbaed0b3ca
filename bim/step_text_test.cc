#include "bim/internal/step_text.h"

#include "gtest/gtest.h"

namespace qstrr::bim::internal {
namespace {

TEST(StepTextTest, DecodesEveryEscapeKind) {
  struct Case {
    std::wstring in;
    std::string want;
  };
  const Case cases[] = {
      {L"K\\S\\|che", "K\u00fcche"},           // \S\: the character + 0x80 (ISO 8859-1)
      {L"Gel\\S\\dnde", "Gel\u00e4nde"},
      {L"Stra\\X\\DFe", "Stra\u00dfe"},        // \X\hh: one ISO 8859-1 byte
      {L"\\X2\\00C400D6\\X0\\", "\u00c4\u00d6"},  // \X2\: UTF-16
      {L"\\X2\\D83DDE00\\X0\\", "\U0001F600"},     // a surrogate pair
      {L"\\X4\\0001F600\\X0\\", "\U0001F600"},     // \X4\: UTF-32
      {L"a\\\\b", "a\\b"},                        // an escaped backslash
      {L"\\PA\\x", "x"},                          // a code page switch
      {L"K\u00fcche", "K\u00fcche"},              // already decoded (by IFC++): unchanged
      {L"C:\\X2\\zz\\X0\\", "C:\\X2\\zz\\X0\\"},  // malformed: left alone
      {L"end\\", "end\\"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(WideToUtf8(DecodeStepEscapes(c.in)), c.want);
  }
}

TEST(StepTextTest, EncodesUtf8AndReplacesInvalidCodePoints) {
  EXPECT_EQ(WideToUtf8(L"A\u00e9\u20ac\U00010348"), "A\u00e9\u20ac\U00010348");
  EXPECT_EQ(WideToUtf8(std::wstring(1, static_cast<wchar_t>(0xD800))), "\uFFFD");
  EXPECT_EQ(WideToUtf8(std::wstring(1, static_cast<wchar_t>(0x110000))), "\uFFFD");
}

}  // namespace
}  // namespace qstrr::bim::internal
