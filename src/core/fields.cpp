// The pieces of a request's field list that are not templates (include/smclab/core/fields.hpp).
#include "smclab/core/fields.hpp"

#include <algorithm>
#include <thread>

namespace smclab::core {

std::vector<std::string> SplitItems(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto at = text.find(separator, start);
    out.push_back(text.substr(start, at == std::string::npos ? at : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

std::string JoinItems(const std::vector<std::string>& items, char separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i > 0 ? std::string(1, separator) : "") + items[i];
  return out;
}

std::string FieldItemText(const std::string& field, const nlohmann::ordered_json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return v.dump();
  throw FieldError(field, JsonText(v), "must be a string, a number or a boolean");
}

int ResolveThreads(int threads, const std::string& field) {
  if (threads < 0)
    throw FieldError(field, std::to_string(threads), "must be >= 0 (0 = every core)");
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace smclab::core
