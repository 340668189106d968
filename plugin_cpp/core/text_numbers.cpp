#include "text_numbers.h"

#include <charconv>
#include <clocale>
#include <cstdlib>
#include <locale.h>
#include <string>
#include <system_error>

namespace mf {
namespace {

inline bool space(char c) { return c == ' ' || (c >= 9 && c <= 13); }

// strtod in the C locale (never the host's decimal comma), for what from_chars calls out of range.
double c_locale_strtod(const char* first, const char* last) {
  static const locale_t c = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
  const std::string token(first, last);
  return strtod_l(token.c_str(), nullptr, c);
}

template <class T, class Parse>
bool parse(const char* text, std::size_t size, std::vector<T>& out, std::size_t* bad, Parse one) {
  out.clear();
  out.reserve(size / 8);
  const char* p = text;
  const char* const end = text + size;
  while (true) {
    while (p < end && space(*p)) ++p;
    if (p == end) return true;
    const char* q = p;
    while (q < end && !space(*q)) ++q;
    T v;
    if (!one(p, q, v)) {
      if (bad) *bad = static_cast<std::size_t>(p - text);
      return false;
    }
    out.push_back(v);
    p = q;
  }
}

// A '+' sign as strtod takes it: only before a digit, '.', or a letter of inf / nan.
inline const char* skip_plus(const char* p, const char* q) {
  return (q - p > 1 && *p == '+' && p[1] != '-' && p[1] != '+') ? p + 1 : p;
}

}  // namespace

bool parse_doubles(const char* text, std::size_t size, std::vector<double>& out, std::size_t* bad) {
  return parse(text, size, out, bad, [](const char* p, const char* q, double& v) {
    const char* s = skip_plus(p, q);
    const auto r = std::from_chars(s, q, v, std::chars_format::general);
    if (r.ptr != q) return false;
    if (r.ec == std::errc::result_out_of_range) v = c_locale_strtod(p, q);  // +-inf or +-0, as strtod
    else if (r.ec != std::errc()) return false;
    return true;
  });
}

bool parse_int64s(const char* text, std::size_t size, std::vector<std::int64_t>& out, std::size_t* bad) {
  return parse(text, size, out, bad, [](const char* p, const char* q, std::int64_t& v) {
    const char* s = skip_plus(p, q);
    const auto r = std::from_chars(s, q, v, 10);
    return r.ptr == q && r.ec == std::errc();
  });
}

}  // namespace mf
