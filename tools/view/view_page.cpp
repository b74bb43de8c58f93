#include "view_page.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "viewer_assets.hpp"  // generated: kViewerHtml, kViewerJs (tools/viewer/)

namespace handplan::view {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ViewError("cannot read '" + p.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool has_three(const fs::path& dir) {
  return fs::exists(dir / "build" / "three.core.js") && fs::exists(dir / "build" / "three.module.js");
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// The names of `{ a, b as c }` as an object pattern or literal: import
// bindings `{ a, b: c }` (take b, call it c), export entries `{ a, c: b }`
// (expose b as c).
std::string rewrite_names(const std::string& list, bool for_export) {
  std::string out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    if (item.empty()) continue;
    const auto as = item.find(" as ");
    std::string entry = item;
    if (as != std::string::npos) {
      const std::string a = trim(item.substr(0, as)), b = trim(item.substr(as + 4));
      entry = for_export ? b + ": " + a : a + ": " + b;
    }
    out += (out.empty() ? "" : ", ") + entry;
  }
  return "{ " + out + " }";
}

// One ES module's text as a function body: `import { ... } from '<from>';`
// becomes `const { ... } = <binding>;`, `export { ... } from '<from>';` is
// dropped (the namespace merges the imported module's exports anyway), the
// final `export { ... };` becomes `return { ... };`. Any other import or
// export statement at the start of a line is an error: this is not a general
// bundler, it knows three's build layout.
std::string module_body(const std::string& text, const std::string& file, const std::string& from,
                        const std::string& binding) {
  std::string out;
  std::size_t pos = 0;
  int line_no = 0;
  bool returned = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const bool is_import = line.rfind("import ", 0) == 0, is_export = line.rfind("export ", 0) == 0;
    if (!is_import && !is_export) {
      out += line;
      out += '\n';
      continue;
    }
    const auto open = line.find('{'), close = line.rfind('}');
    const std::string tail = close == std::string::npos ? "" : trim(line.substr(close + 1));
    const std::string from_clause = "from '" + from + "';";
    if (open == std::string::npos || close == std::string::npos || close < open) {
      throw ViewError(file + ":" + std::to_string(line_no) + ": an import/export form handplan view does not know");
    }
    const std::string names = line.substr(open + 1, close - open - 1);
    if (is_import && !from.empty() && tail == from_clause) {
      out += "const " + rewrite_names(names, false) + " = " + binding + ";\n";
    } else if (is_export && !from.empty() && tail == from_clause) {
      out += '\n';
    } else if (is_export && tail == ";") {
      out += "return " + rewrite_names(names, true) + ";\n";
      returned = true;
    } else {
      throw ViewError(file + ":" + std::to_string(line_no) + ": an import/export form handplan view does not know");
    }
  }
  if (!returned) throw ViewError(file + ": no final export list (not three's build layout)");
  return out;
}

// Text placed inside a <script> element must not end it.
std::string script_safe_code(std::string code, const std::string& file) {
  if (code.find("<!--") != std::string::npos || code.find("<script") != std::string::npos) {
    throw ViewError(file + ": contains '<!--' or '<script', which a script element cannot hold");
  }
  std::size_t p = 0;
  while ((p = code.find("</", p)) != std::string::npos) {
    code.replace(p, 2, "<\\/");
    p += 3;
  }
  return code;
}

void replace_once(std::string& page, const std::string& token, const std::string& text) {
  const auto p = page.find(token);
  if (p == std::string::npos) throw ViewError("the viewer template lacks " + token);
  page.replace(p, token.size(), text);
}

}  // namespace

std::string find_three_dir(const std::string& given) {
  std::vector<std::string> tried;
  auto accept = [&](const std::string& d) {
    if (d.empty()) return false;
    tried.push_back(d);
    return has_three(d);
  };
  if (!given.empty()) {
    if (accept(given)) return given;
    throw ViewError("--three-dir '" + given + "' holds no build/three.core.js and build/three.module.js");
  }
  if (const char* env = std::getenv("HANDPLAN_THREE_DIR"); env != nullptr && *env != '\0') {
    if (accept(env)) return env;
    throw ViewError(std::string("HANDPLAN_THREE_DIR '") + env + "' holds no build/three.core.js and build/three.module.js");
  }
  if (accept(HANDPLAN_VIEWER_THREE_DIR)) return HANDPLAN_VIEWER_THREE_DIR;
  std::string where;
  for (const auto& t : tried) where += (where.empty() ? "" : ", ") + t;
  throw ViewError("three.js is not installed (looked in " + where +
                  "): run tools/setup.sh (npm ci in tools/viewer), or give the three package's folder with "
                  "--three-dir or HANDPLAN_THREE_DIR");
}

std::string three_classic_script(const std::string& three_dir) {
  const fs::path build = fs::path(three_dir) / "build";
  const std::string core_file = (build / "three.core.js").string(), module_file = (build / "three.module.js").string();
  const std::string core = module_body(read_text(core_file), core_file, "", "");
  const std::string module = module_body(read_text(module_file), module_file, "./three.core.js", "__threeCore");
  std::string script;
  script += "var THREE = (function () {\n'use strict';\nconst __threeCore = (function () {\n'use strict';\n";
  script += core;
  script += "})();\nconst __threeModule = (function () {\n'use strict';\n";
  script += module;
  script += "})();\nreturn Object.freeze(Object.assign({}, __threeCore, __threeModule));\n})();\n";
  return script_safe_code(script, core_file);
}

std::string script_safe_json(const nlohmann::json& data) {
  const std::string raw = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(raw.size() + raw.size() / 16);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const char c = raw[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && i + 2 < raw.size() && raw[i + 1] == '\x80' && (raw[i + 2] == '\xa8' || raw[i + 2] == '\xa9')) {
      out += raw[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";  // line and paragraph separators
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string page_html(const nlohmann::json& data, const std::string& three_dir) {
  std::string page(kViewerHtml);
  replace_once(page, "<!--handplan:three-->", "<script>\n" + three_classic_script(three_dir) + "</script>");
  replace_once(page, "<!--handplan:data-->",
               "<script type=\"application/json\" id=\"handplan-view-data\">" + script_safe_json(data) + "</script>");
  replace_once(page, "<!--handplan:viewer-->", "<script>\n" + script_safe_code(kViewerJs, "viewer.js") + "</script>");
  return page;
}

void write_page(const std::string& file, const nlohmann::json& data, const std::string& three_dir) {
  const std::string page = page_html(data, three_dir);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw ViewError("cannot write '" + file + "'");
  out << page;
  if (!out.flush()) throw ViewError("cannot write '" + file + "'");
}

}  // namespace handplan::view
