// Composition: files, --controller, --set (internal/compose.h).
#include <mambosim/scenario/internal/compose.h>

#include <cctype>
#include <set>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include <mambosim/io/text_file.h>

namespace mambosim::detail {
namespace {

/// `over`'s keys replace `base`'s, recursing into mappings present in both.
void MergeInto(yaml::Node& base, const yaml::Node& over) {
  for (const auto& kv : over.entries()) {
    const std::string& k = kv.key.Scalar();
    yaml::Node* b = base.Find(k);
    if (kv.value.IsMap() && b && b->IsMap()) MergeInto(*b, kv.value);
    else base.Set(k, kv.value);
  }
}

/// If tree[key] is a string, replace it by the file it names (relative to `base_dir`); if it is a
/// mapping with `file:`, load that file and apply the mapping's other keys on top (their errors
/// name the scenario and their line). Returns a copy of the file's own tree (the nominal values),
/// or of the inline mapping when there is no file.
yaml::Node InlineFile(yaml::Node& tree, const std::string& key, const fs::path& base_dir,
                      const std::string& scenario_file, Provenance& prov) {
  const yaml::Node& n = std::as_const(tree)[key];
  if (!n.IsDefined()) return yaml::Node();
  yaml::Node keys_beside = yaml::Node::MakeMap();
  bool has_file_key = false;
  std::string name;
  if (n.IsScalar()) {
    name = n.Scalar();
  } else if (n.IsMap() && n["file"].IsDefined()) {
    const yaml::Node& f = n["file"];
    if (!f.IsScalar() || f.Scalar().empty())
      throw ConfigError(scenario_file, f.Line(), key + ".file", "expected a file name");
    name = f.Scalar();
    has_file_key = true;
    // (A key given twice beside it was refused when the scenario was parsed.)
    for (const auto& kv : n.entries())
      if (kv.key.Scalar() != "file") keys_beside.Set(kv.key.Scalar(), kv.value);
  } else {
    return n;
  }
  const fs::path file = (base_dir / name).lexically_normal();
  // Named by `--set KEY=FILE`: a file that cannot be read is that override's error; once read,
  // its values are the file's, blamed on its lines (and replace what earlier overrides set inside).
  const Provenance::Source named_by = prov.Origin(key);
  yaml::Node loaded = yaml::LoadFile(file.string(), named_by.is_override ? named_by.origin : scenario_file, key);
  if (!loaded.IsMap()) throw ConfigError(file.string(), 1, "", "expected a mapping of keys");
  if (named_by.is_override) {
    const auto at_or_below = [&key](const std::string& k) { return k == key || k.rfind(key + ".", 0) == 0; };
    for (auto it = prov.overrides.begin(); it != prov.overrides.end();)
      it = at_or_below(it->first) ? prov.overrides.erase(it) : std::next(it);
    for (auto it = prov.created.begin(); it != prov.created.end();)  // (created: section → its override's key)
      it = at_or_below(it->first) || at_or_below(it->second) ? prov.created.erase(it) : std::next(it);
    for (auto it = prov.files.begin(); it != prov.files.end();)
      it = it->first.rfind(key + ".", 0) == 0 ? prov.files.erase(it) : std::next(it);
  }
  const yaml::Node nominal = loaded;
  yaml::Node& inlined = tree.Set(key, std::move(loaded));
  prov.files[key] = file.string();
  if (has_file_key) {
    MergeInto(inlined, keys_beside);
    for (const auto& kv : keys_beside.entries()) prov.files[key + "." + kv.key.Scalar()] = scenario_file;
  }
  return nominal;
}

/// LoadOptions::search_dirs: the scenario's folder and its parent, then `dirs`.
std::string FindControllerFile(const std::string& name, const fs::path& scenario_dir, const std::vector<std::string>& dirs) {
  if (name.find('/') != std::string::npos || (name.size() > 5 && name.substr(name.size() - 5) == ".yaml")) return name;
  // A scenario given by a bare file name has an empty folder: the current one.
  const fs::path folder = (scenario_dir.empty() ? fs::current_path() : fs::absolute(scenario_dir)).lexically_normal();
  std::vector<fs::path> roots = {folder, folder.parent_path()};
  for (const auto& d : dirs) roots.push_back(d);
  std::set<std::string> available;
  for (const auto& r : roots) {
    const fs::path f = r / "configs" / "controllers" / (name + ".yaml");
    if (fs::exists(f)) return f.lexically_normal().string();
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(r / "configs" / "controllers", ec))
      if (e.path().extension() == ".yaml") available.insert(e.path().stem().string());
  }
  std::string names, searched;
  for (const auto& a : available) names += (names.empty() ? "" : ", ") + a;
  for (const auto& r : roots) searched += (searched.empty() ? "" : ", ") + Printable(r.string());
  throw ConfigError("--controller " + Printable(name), 0, "",
                    fmt::format("no configs/controllers/{}.yaml in {} (the scenario's folder and its parent, then the "
                                "search directories); available: {}",
                                Printable(name), searched, names.empty() ? "none" : names));
}

/// Apply one --set KEY=VALUE. Every error names the override as given, "--set KEY=VALUE", with
/// its whole dotted key.
void ApplyOverride(yaml::Node& root, const std::string& spec, Provenance& prov) {
  const std::string origin = "--set " + Printable(spec);
  if (const std::string why = Utf8Problem(spec); !why.empty()) throw ConfigError(origin, 0, "", why);
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw ConfigError(origin, 0, "", "expected KEY=VALUE (e.g. --set vehicle.mass=0.07)");
  const std::string key = spec.substr(0, eq);
  const std::string value = spec.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : parts) {
    bool ok = !part.empty();
    for (const char ch : part) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    if (!ok)
      throw ConfigError(origin, 0, key, "expected a dotted key: names of letters, digits and _ joined by '.' "
                                        "(e.g. controller.lqr.max_error.z)");
  }
  if (value.find_first_not_of(" \t") == std::string::npos)
    throw ConfigError(origin, 0, key, "expected a value after '=' (null or ~ for none)");
  yaml::Node parsed = yaml::ParseDocument(value, origin, key);
  yaml::Node* section = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path = Join(path, parts[i]);
    yaml::Node* child = section->Find(parts[i]);
    if (!child || child->IsNull()) {
      child = &section->Set(parts[i], yaml::Node::MakeMap());
      if (!prov.created.count(path)) prov.created[path] = key;
    } else if (!child->IsMap()) {
      throw ConfigError(origin, 0, key, fmt::format("{} is not a section (it holds {})", path,
                                                    child->IsSequence() ? "a list" : "a value"));
    }
    section = child;
  }
  section->Set(parts.back(), std::move(parsed));
  prov.overrides[key] = origin;
}

}  // namespace

ComposedScenario ComposeScenario(const std::string& path, const LoadOptions& options) {
  Provenance prov;
  prov.files[""] = path;
  yaml::Node root = yaml::LoadFile(path);
  if (!root.IsMap()) throw ConfigError(path, 1, "", "expected a mapping of keys");
  const fs::path base = fs::path(path).parent_path();
  yaml::Node nominal_vehicle = InlineFile(root, "vehicle", base, path, prov);
  InlineFile(root, "estimator", base, path, prov);
  if (!options.controller.empty()) {
    if (const std::string why = Utf8Problem(options.controller); !why.empty())
      throw ConfigError("--controller " + Printable(options.controller), 0, "", why);
    const std::string file = FindControllerFile(options.controller, base, options.search_dirs);
    yaml::Node loaded = yaml::LoadFile(file, "--controller " + options.controller, "");
    if (!loaded.IsMap()) throw ConfigError(file, 1, "", "expected a mapping of keys");
    root.Set("controller", std::move(loaded));
    prov.files["controller"] = file;
  } else {
    InlineFile(root, "controller", base, path, prov);
  }
  return {std::move(root), std::move(prov), std::move(nominal_vehicle)};
}

void ApplyOverrides(yaml::Node& tree, Provenance& prov, yaml::Node& nominal, const std::string& path,
                    const std::vector<std::string>& overrides) {
  const fs::path base = fs::path(path).parent_path();
  for (const auto& spec : overrides) {
    ApplyOverride(tree, spec, prov);
    // `--set vehicle=FILE`, `--set controller=FILE` and `--set estimator=FILE` name a file like
    // the scenario's own keys do (at once, so that later `--set KEY.x=...` change it); a vehicle
    // file named so is then the nominal vehicle too (controller.model: nominal).
    for (const char* key : {"vehicle", "controller", "estimator"}) {
      const yaml::Node& n = std::as_const(tree)[key];
      if (!n.IsScalar() && !(n.IsMap() && n["file"].IsDefined())) continue;
      yaml::Node loaded = InlineFile(tree, key, base, path, prov);
      if (std::string_view(key) == "vehicle") nominal = std::move(loaded);
    }
  }
}

}  // namespace mambosim::detail
