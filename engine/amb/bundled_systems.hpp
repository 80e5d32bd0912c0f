#pragma once
// The JSON text of the bundled system files (resources/systems/), embedded at build time.
#include <map>
#include <string>

namespace ambstudio::amb {
const std::map<std::string, std::string>& bundled_system_files();
}
