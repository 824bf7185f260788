// Which tracked species a table row's element is, shared by the W7 and AG89
// readers (both list elements by symbol and atomic number).

#include <string>

#include "mpsph/core/error.hpp"
#include "table_text.hpp"
#include "yield_files.hpp"

namespace mpsph::chemistry::detail {

int tracked_element(std::string_view symbol, int z, const std::filesystem::path& file, int line) {
  for (int s = 0; s < species::Other; ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (kSymbols[i] == symbol || kAtomicNumbers[i] == z) {
      if (kSymbols[i] != symbol || kAtomicNumbers[i] != z) {
        throw Error(where(file, line) + "element '" + std::string(symbol) + "' with Z = " +
                    std::to_string(z) + ": " + std::string(kSymbols[i]) + " has Z = " +
                    std::to_string(kAtomicNumbers[i]));
      }
      return s;
    }
  }
  return -1;
}

}  // namespace mpsph::chemistry::detail
