// granmix's version as `granmix --version` prints it and the files record
// it: the project's version and the git commit it was built from, or a note
// that the commit is unknown (a source tree without .git). The definition is
// generated at build time by cmake/version.cmake.
#pragma once

namespace granmix::io {

const char* version_text();

}  // namespace granmix::io
