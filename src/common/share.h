// Where the files the stack ships (config/, sim/tracks/) are found: in the checkout, from
// its root as the working directory; in an install, under <prefix>/share/occ next to the
// binaries in <prefix>/bin (README.md "Install"). $OCC_SHARE names another folder.
#pragma once

#include <string>

namespace occ {

// $OCC_SHARE when set, else <dir of this executable>/../share/occ when it holds config/
// (an install); empty otherwise (a build tree: the checkout is the working directory).
std::string InstalledShareDir();

// A default path such as "config/robot.yaml": unchanged when absolute or when it exists
// from the working directory (the checkout); else the same path under InstalledShareDir()
// when it exists there; else unchanged, so that the error names the path that was asked.
std::string ResolveShared(const std::string& relative);

}  // namespace occ
