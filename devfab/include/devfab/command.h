// The devfab command: `devfab field` computes the cross-field and traces candidate paths of
// a mesh (thesis 4.2.1, 4.2.4) and writes them with a picture, `devfab field --bench` times
// the stages, `devfab generate` writes the procedural example surfaces. The logic lives
// here, not in main(), so tests drive the command exactly as a user does.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace devfab {

// The whole command line (arguments without the program name). Reports go to `out`; a
// failure is one line on `err`. Returns the exit status: 0 done, 2 bad input or arguments,
// 3 numerical failure.
int devfab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err);

std::string usage();

}  // namespace devfab
