// Wavefront MTL reader. The format is Wavefront's "Material Library Files (.mtl)" (Advanced
// Visualizer manual, appendix B1); only the diffuse colour, the dissolve and the diffuse map
// are read, since they are what glTF's baseColor can hold without guessing at a shading model.
#include "io/mtl_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <string_view>

#include "io/face_origins.h"
#include "io/obj_text.h"
#include "util/error.h"

namespace fdtess {
namespace {

// A texture-map option and how many values follow it (the spec's -o, -s and -t take one to
// three numbers; the others a fixed count).
struct MapOption {
  std::string_view name;
  int min_values, max_values;
};
constexpr MapOption kMapOptions[] = {
    {"-blendu", 1, 1}, {"-blendv", 1, 1}, {"-bm", 1, 1},    {"-boost", 1, 1},
    {"-cc", 1, 1},     {"-clamp", 1, 1},  {"-imfchan", 1, 1}, {"-mm", 2, 2},
    {"-o", 1, 3},      {"-s", 1, 3},      {"-t", 1, 3},     {"-texres", 1, 1},
    {"-type", 1, 1}};

class MtlParser {
 public:
  explicit MtlParser(const std::string& path)
      : path_(path), folder_(std::filesystem::path(path).parent_path()) {}
  void parse_line(std::string_view line, std::size_t number);
  MtlLibrary finish() { return std::move(library_); }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, line_label(line_), message);
  }
  void warn(const std::string& message) {
    library_.warnings.push_back(path_ + ":" + line_label(line_) + ": " + message);
  }
  double number(Fields& fields, std::string_view field) const;
  void parse_diffuse(Fields& fields);
  void parse_dissolve(Fields& fields, bool transparency);
  void parse_map(Fields& fields);

  std::string path_;
  std::filesystem::path folder_;
  MtlLibrary library_;
  std::size_t line_ = 0;
  SoupMaterial* current_ = nullptr;  // null before the first newmtl and in a repeated one
  bool has_d_ = false;               // the current material has `d`, which wins over `Tr`
  std::set<std::string, std::less<>> names_;
  std::optional<SoupMaterial> repeated_;  // a repeated newmtl is parsed (checked), then dropped
  bool warned_orphan_ = false;
};

double MtlParser::number(Fields& fields, std::string_view field) const {
  const std::optional<double> value = parse_number(field);
  if (!value || !std::isfinite(*value)) {
    fail("column " + std::to_string(fields.column(field)) + ": '" +
         std::string(field.substr(0, 40)) + "' is not a finite number");
  }
  return *value;
}

void MtlParser::parse_line(std::string_view line, std::size_t number) {
  line_ = number;
  if (number == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);
  Fields fields(line);
  const auto keyword = fields.next();
  if (!keyword) return;
  if (*keyword == "newmtl") {
    const std::string name(fields.rest());
    if (name.empty()) fail("newmtl needs a material name");
    has_d_ = false;
    if (names_.insert(name).second) {
      library_.materials.push_back(SoupMaterial{name, {}, {}, {}});
      current_ = &library_.materials.back();
    } else {
      warn("material '" + name + "' is defined again; the first definition is kept");
      repeated_ = SoupMaterial{name, {}, {}, {}};
      current_ = &*repeated_;
    }
    return;
  }
  const bool read = *keyword == "Kd" || *keyword == "d" || *keyword == "Tr" || *keyword == "map_Kd";
  if (!read) return;
  if (!current_) {
    // Built by appending: GCC 12 warns (-Wrestrict, falsely) on "'" + std::string here.
    std::string message(1, '\'');
    message.append(*keyword).append("' before any newmtl is ignored");
    if (!warned_orphan_) warn(message);
    warned_orphan_ = true;
    return;
  }
  if (*keyword == "Kd") parse_diffuse(fields);
  else if (*keyword == "map_Kd") parse_map(fields);
  else parse_dissolve(fields, *keyword == "Tr");
}

void MtlParser::parse_diffuse(Fields& fields) {
  std::vector<double> values;
  while (const auto field = fields.next()) {
    if (values.empty() && (*field == "spectral" || *field == "xyz")) {
      warn("Kd " + std::string(*field) + " is not supported; the colour is ignored");
      return;
    }
    values.push_back(number(fields, *field));
  }
  if (values.size() != 1 && values.size() != 3) {
    fail("Kd needs 1 or 3 numbers (r g b), found " + std::to_string(values.size()));
  }
  if (values.size() == 1) values.resize(3, values[0]);
  current_->diffuse = std::array<double, 3>{values[0], values[1], values[2]};
}

// `d [-halo] factor`, or `Tr factor` (transparency, 1 - d), which some exporters write instead.
void MtlParser::parse_dissolve(Fields& fields, bool transparency) {
  auto field = fields.next();
  if (!transparency && field == "-halo") field = fields.next();
  if (!field) fail(std::string(transparency ? "Tr" : "d") + " needs a number");
  const double value = number(fields, *field);
  if (const auto extra = fields.next()) {
    fail("column " + std::to_string(fields.column(*extra)) + ": " +
         (transparency ? "Tr" : "d") + " takes one number");
  }
  if (transparency) {
    if (!has_d_) current_->dissolve = 1.0 - value;
    return;
  }
  current_->dissolve = value;
  has_d_ = true;
}

// `map_Kd [-option values...] file name`: the options are checked and skipped.
void MtlParser::parse_map(Fields& fields) {
  for (;;) {
    Fields peek = fields;
    const auto field = peek.next();
    if (!field) fail("map_Kd needs a file name");
    const auto* option = std::find_if(std::begin(kMapOptions), std::end(kMapOptions),
                                      [&](const MapOption& o) { return o.name == *field; });
    if (option == std::end(kMapOptions)) break;
    fields = peek;
    for (int i = 0; i < option->max_values; ++i) {
      Fields value_peek = fields;
      const auto value = value_peek.next();
      if (!value) {
        if (i < option->min_values) fail("map_Kd " + std::string(*field) + " needs a value");
        break;
      }
      // Past the required count, -o/-s/-t take further values only while they are numbers.
      if (i >= option->min_values && !parse_number(*value)) break;
      fields = value_peek;
    }
  }
  std::string name(fields.rest());
  std::replace(name.begin(), name.end(), '\\', '/');
  const std::filesystem::path file(name);
  current_->diffuse_map = file.is_absolute() ? name : (folder_ / file).string();
}

}  // namespace

MtlLibrary read_mtl(std::istream& in, const std::string& path) {
  MtlParser parser(path);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) parser.parse_line(line, ++number);  // '\r' is a blank
  if (in.bad()) throw InputError(path, line_label(number + 1), "read error");
  return parser.finish();
}

}  // namespace fdtess
