#pragma once

// A study's request, its fields listed once (docs/architecture.md, "One shape for a study"): a
// command's options and --help, the JSON record of a result and Python's keywords are
// all made from one FieldList. A field reads and writes its member as text (one item per
// command-line occurrence) and as JSON; a bad value is a FieldError naming the field, which each
// face words in its own spelling.

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "smclab/core/config.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/names.hpp"

namespace smclab::core {

/// What a field holds on the command line.
enum class FieldKind {
  kValue,  ///< One value (a list of names is one comma-separated value: --objectives a,b).
  kList,   ///< Given once per item on the command line (--set a=1 --set b=2).
  kFlag,   ///< A switch: --resume (true when given), --no-plots (false when given).
};

/// A field as a face sees it, whatever the request.
struct FieldInfo {
  std::string name;  ///< snake_case: the JSON key and the Python keyword ("refine_evals").
  std::string cli;   ///< The option: "refine-evals", "controller,c", "no-plots".
  std::string help;
  FieldKind kind{FieldKind::kValue};
  bool recorded{true};  ///< Part of the request a result records.
  /// What separates the items of a value that holds several (a JSON array is joined with it).
  char separator{','};
  /// The long option without its short letter ("controller" of "controller,c").
  std::string option() const { return cli.substr(0, cli.find(',')); }
};

/// One field of a request R.
template <typename R>
struct Field : FieldInfo {
  /// The value as command-line text: one item per occurrence ({} for an unset optional, an empty
  /// list or a flag that is off).
  std::function<std::vector<std::string>(const R&)> text;
  /// Reads one command-line value (a list: one item, appended; a flag: "" sets it). Throws
  /// FieldError naming the field, the text and what is allowed.
  std::function<void(R*, const std::string&)> parse;
  /// The value as JSON (numbers as numbers, lists as arrays, null when unset).
  std::function<nlohmann::ordered_json(const R&)> json;
  bool IsDefault(const R& r) const {
    static const R defaults;
    return text(r) == text(defaults);
  }
};

/// "a,b,,c" -> {a, b, "", c}: the items, empty ones kept for the caller to refuse.
std::vector<std::string> SplitItems(const std::string& text, char separator = ',');
std::string JoinItems(const std::vector<std::string>& items, char separator = ',');
/// The JSON value of a request field as the text its parse takes (a string as itself, a number
/// as written, a boolean as true/false); throws FieldError for anything else.
std::string FieldItemText(const std::string& field, const nlohmann::ordered_json& v);

/// Every field of a request R, in the order --help lists them.
template <typename R>
class FieldList {
 public:
  explicit FieldList(std::vector<Field<R>> fields) : fields_(std::move(fields)) {}
  const std::vector<Field<R>>& fields() const { return fields_; }
  auto begin() const { return fields_.begin(); }
  auto end() const { return fields_.end(); }
  const Field<R>* Find(std::string_view name) const {
    for (const Field<R>& f : fields_) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }

  /// The fields as a JSON object: the recorded ones (every one, defaults included, so that a
  /// later change of a default does not change what an old record means), or all of them.
  std::string Json(const R& r, bool recorded_only = true) const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const Field<R>& f : fields_) {
      if (f.recorded || !recorded_only) j[f.name] = f.json(r);
    }
    return JsonText(j);
  }

  /// A request from a JSON object (`source` names it in messages): the fields it holds, the rest
  /// at their defaults; null leaves a field at its default. Throws core::InputError when the
  /// text is not a JSON object or names no field, FieldError for a bad value.
  R FromJson(std::string_view text, const std::string& source) const {
    R r;
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(text);
    } catch (const std::exception& e) {
      throw InputError("request '" + source + "': not JSON (" + e.what() + ")");
    }
    if (!j.is_object()) throw InputError("request '" + source + "': not a JSON object");
    for (const auto& entry : j.items()) {
      const std::string name = entry.key();
      const nlohmann::ordered_json& value = entry.value();
      const Field<R>* f = Find(name);
      if (f == nullptr) {
        throw InputError("request '" + source + "': unknown field '" + name + "'");
      }
      if (value.is_null()) continue;
      if (!value.is_array()) {
        f->parse(&r, FieldItemText(name, value));
      } else if (f->kind == FieldKind::kList) {
        for (const auto& v : value) f->parse(&r, FieldItemText(name, v));
      } else {
        std::vector<std::string> items;
        for (const auto& v : value) items.push_back(FieldItemText(name, v));
        if (!items.empty()) f->parse(&r, JoinItems(items, f->separator));
      }
    }
    return r;
  }

 private:
  std::vector<Field<R>> fields_;
};

/// The value types a field can have, each as command-line text and JSON. A bad text throws
/// FieldError(field, text, what is allowed).
template <typename T>
struct FieldCodec;

namespace fields_detail {
/// Strict integer parse (no sign for unsigned types, no fraction, no trailing text).
template <typename T>
T ParseInteger(const std::string& field, const std::string& text) {
  T x{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw FieldError(field, text,
                     std::is_unsigned_v<T>
                         ? "must be an unsigned integer (0 to 18446744073709551615)"
                         : "must be an integer");
  }
  return x;
}
}  // namespace fields_detail

template <>
struct FieldCodec<std::string> {
  static std::vector<std::string> Text(const std::string& v) {
    return v.empty() ? std::vector<std::string>{} : std::vector<std::string>{v};
  }
  static void Parse(const std::string&, const std::string& t, std::string* v) { *v = t; }
  static nlohmann::ordered_json ToJson(const std::string& v) { return v; }
};
template <typename T>
requires std::is_integral_v<T>
struct FieldCodec<T> {
  static std::vector<std::string> Text(T v) { return {std::to_string(v)}; }
  static void Parse(const std::string& f, const std::string& t, T* v) {
    *v = fields_detail::ParseInteger<T>(f, t);
  }
  static nlohmann::ordered_json ToJson(T v) { return v; }
};
template <>
struct FieldCodec<double> {
  static std::vector<std::string> Text(double v) { return {ShortestNumber(v)}; }
  static void Parse(const std::string& f, const std::string& t, double* v) {
    const auto x = ParseDouble(t);
    if (!x) throw FieldError(f, t, "must be a finite number");
    *v = *x;
  }
  static nlohmann::ordered_json ToJson(double v) { return v; }
};
/// An optional value: unset until given (text and JSON: none, null).
template <typename T>
struct FieldCodec<std::optional<T>> {
  static std::vector<std::string> Text(const std::optional<T>& v) {
    return v ? FieldCodec<T>::Text(*v) : std::vector<std::string>{};
  }
  static void Parse(const std::string& f, const std::string& t, std::optional<T>* v) {
    T x{};
    FieldCodec<T>::Parse(f, t, &x);
    *v = x;
  }
  static nlohmann::ordered_json ToJson(const std::optional<T>& v) {
    return v ? FieldCodec<T>::ToJson(*v) : nlohmann::ordered_json(nullptr);
  }
};

namespace fields_detail {
/// A field's description, its functions to be filled in by the builder.
template <typename R>
Field<R> Named(std::string name, std::string cli, std::string help, FieldKind kind, bool recorded) {
  Field<R> f;
  f.name = std::move(name);
  f.cli = std::move(cli);
  f.help = std::move(help);
  f.kind = kind;
  f.recorded = recorded;
  return f;
}
}  // namespace fields_detail

/// A field bound to a member, its codec chosen by the member's type.
template <typename R, typename T>
Field<R> ValueField(std::string name, std::string cli, std::string help, T R::*member,
                    bool recorded = true) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kValue, recorded);
  f.text = [member](const R& r) { return FieldCodec<T>::Text(r.*member); };
  f.parse = [member, field = f.name](R* r, const std::string& t) {
    FieldCodec<T>::Parse(field, t, &(r->*member));
  };
  f.json = [member](const R& r) { return FieldCodec<T>::ToJson(r.*member); };
  return f;
}

/// A field of repeated items (--set a=1 --set b=2).
template <typename R>
Field<R> ListField(std::string name, std::string cli, std::string help,
                   std::vector<std::string> R::*member, bool recorded = true) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kList, recorded);
  f.text = [member](const R& r) { return r.*member; };
  f.parse = [member](R* r, const std::string& t) { (r->*member).push_back(t); };
  f.json = [member](const R& r) { return nlohmann::ordered_json(r.*member); };
  return f;
}

/// A field of items in one value, "a,b,c" (each item non-empty; an empty value leaves none).
/// `separator` splits them ('/' where an item holds commas); `empty_item`, when given, is the
/// text that stands for an empty item ("-").
template <typename R>
Field<R> ItemsField(std::string name, std::string cli, std::string help,
                    std::vector<std::string> R::*member, char separator = ',',
                    std::string empty_item = "", bool recorded = true) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kValue, recorded);
  f.separator = separator;
  f.text = [member, separator, empty_item](const R& r) {
    if ((r.*member).empty()) return std::vector<std::string>{};
    std::vector<std::string> shown;
    for (const std::string& s : r.*member) shown.push_back(s.empty() ? empty_item : s);
    return std::vector<std::string>{JoinItems(shown, separator)};
  };
  f.parse = [member, separator, empty_item, field = f.name](R* r, const std::string& t) {
    std::vector<std::string> items;
    for (const std::string& item : SplitItems(t, separator)) {
      if (item.empty()) {
        throw FieldError(
            field, t,
            std::string("must be items separated by '") + separator + "' with no empty item");
      }
      items.push_back(!empty_item.empty() && item == empty_item ? std::string() : item);
    }
    r->*member = std::move(items);
  };
  f.json = [member](const R& r) { return nlohmann::ordered_json(r.*member); };
  return f;
}

/// A field of numbers in one value, "1e-3,2e-3" (each a finite number; their range is the
/// request's Validate()'s to check).
template <typename R>
Field<R> NumbersField(std::string name, std::string cli, std::string help,
                      std::vector<double> R::*member, bool recorded = true) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kValue, recorded);
  f.text = [member](const R& r) {
    std::vector<std::string> items;
    for (double x : r.*member) items.push_back(ShortestNumber(x));
    return items.empty() ? std::vector<std::string>{} : std::vector<std::string>{JoinItems(items)};
  };
  f.parse = [member, field = f.name](R* r, const std::string& t) {
    std::vector<double> values;
    for (const std::string& item : SplitItems(t)) {
      const auto x = ParseDouble(item);
      if (!x) throw FieldError(field, item, "must be a number (a comma list of numbers)");
      values.push_back(*x);
    }
    r->*member = std::move(values);
  };
  f.json = [member](const R& r) { return nlohmann::ordered_json(r.*member); };
  return f;
}

/// A field of one name out of a table.
template <typename R, typename E, std::size_t N>
Field<R> EnumField(std::string name, std::string cli, std::string help, E R::*member,
                   const NameTable<E, N>& table, bool recorded = true) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kValue, recorded);
  f.text = [member, &table](const R& r) {
    return std::vector<std::string>{NameOf(table, r.*member)};
  };
  f.parse = [member, &table, field = f.name](R* r, const std::string& t) {
    try {
      r->*member = ParseName(table, field, t);
    } catch (const ConfigError& e) {
      throw FieldError(field, t, e.allowed());
    }
  };
  f.json = [member, &table](const R& r) {
    return nlohmann::ordered_json(NameOf(table, r.*member));
  };
  return f;
}

/// A switch: given on the command line, the member becomes `when_given` (a "no-" option sets
/// false); as JSON and Python a boolean.
template <typename R>
Field<R> FlagField(std::string name, std::string cli, std::string help, bool R::*member,
                   bool when_given, bool recorded = false) {
  Field<R> f = fields_detail::Named<R>(std::move(name), std::move(cli), std::move(help),
                                       FieldKind::kFlag, recorded);
  f.text = [member, when_given](const R& r) {
    return r.*member == when_given ? std::vector<std::string>{""} : std::vector<std::string>{};
  };
  f.parse = [member, when_given, field = f.name](R* r, const std::string& t) {
    if (t.empty()) {
      r->*member = when_given;
    } else if (t == "true" || t == "false") {
      r->*member = t == "true";
    } else {
      throw FieldError(field, t, "must be true or false");
    }
  };
  f.json = [member](const R& r) { return nlohmann::ordered_json(r.*member); };
  return f;
}

/// Threads a study runs on: `threads` when > 0, else every core (at least 1). Throws FieldError
/// for a negative count.
int ResolveThreads(int threads, const std::string& field = "threads");

/// The FieldInfo of every field, for a face that words errors and options generically.
template <typename R>
std::vector<FieldInfo> FieldInfos(const FieldList<R>& list) {
  std::vector<FieldInfo> out;
  for (const Field<R>& f : list) out.push_back(f);
  return out;
}

}  // namespace smclab::core
