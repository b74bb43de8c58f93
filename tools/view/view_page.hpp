// The viewer's page: one self-contained HTML file (docs/VIEWER.md). three.js,
// installed from npm by tools/setup.sh, is inlined as a classic script (a
// page opened from file:// may not load module scripts); the data is a JSON
// block that no name in it can break out of; the page's own script and style
// are built into the program (tools/viewer/viewer.html, viewer.js).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "view_data.hpp"

namespace handplan::view {

// The three package folder (holding build/three.core.js and
// build/three.module.js): `given` when not empty, else $HANDPLAN_THREE_DIR,
// else the one tools/setup.sh installs in the source tree
// (tools/viewer/node_modules/three). Throws ViewError naming where it looked
// and how to install it.
std::string find_three_dir(const std::string& given);

// three's ES modules as one classic script that defines `THREE` (the module
// namespace). Throws ViewError when the files are missing or not in the
// layout this transform knows (three's build/ of release 0.160 and later).
std::string three_classic_script(const std::string& three_dir);

// JSON for a <script type="application/json"> block: `<`, `>`, `&`, U+2028
// and U+2029 written as \u escapes, so that no string in it can end the block
// or open a tag; invalid UTF-8 (a name cut inside a character) is replaced.
std::string script_safe_json(const nlohmann::json& data);

// The whole page.
std::string page_html(const nlohmann::json& data, const std::string& three_dir);

// Writes the page; ViewError when the file cannot be written.
void write_page(const std::string& file, const nlohmann::json& data, const std::string& three_dir);

}  // namespace handplan::view
