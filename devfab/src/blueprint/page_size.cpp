// Page sizes of the blueprint (see blueprint.h), apart from the layout so that reading the
// command line needs none of the geometry.
#include "devfab/blueprint.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace devfab {

PageSize parse_page_size(const std::string& text, const std::string& option) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "a4") return {210.0, 297.0};
  if (lower == "a3") return {297.0, 420.0};
  if (lower == "letter") return {215.9, 279.4};
  // "<W>x<H>mm" with plain decimal numbers: no signs, exponents, "inf" or hexadecimal.
  auto decimal = [](const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789.") == std::string::npos &&
           s.find_first_of("0123456789") != std::string::npos && std::count(s.begin(), s.end(), '.') <= 1;
  };
  const std::size_t x = lower.find('x');
  if (lower.size() > 2 && lower.compare(lower.size() - 2, 2, "mm") == 0 && x != std::string::npos) {
    const std::string w = lower.substr(0, x), h = lower.substr(x + 1, lower.size() - x - 3);
    if (decimal(w) && decimal(h)) {
      const PageSize size{std::strtod(w.c_str(), nullptr), std::strtod(h.c_str(), nullptr)};
      // 400 digits read as infinity, which only the blueprint would refuse, after the run.
      if (size.width_mm > 0.0 && size.height_mm > 0.0 && std::isfinite(size.width_mm) && std::isfinite(size.height_mm))
        return size;
    }
  }
  throw fabcore::InputError(option + ": \"" + text +
                            "\" is not a page size; use A4, A3, letter or WxHmm such as 600x400mm");
}

}  // namespace devfab
