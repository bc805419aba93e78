/// @file kinds_command.hpp
/// `resbed kinds`: every registered plant kind, agent kind, design kind and
/// summary section, with what it models and its scenario keys.
#pragma once

namespace resbed {

/// Prints the registry to stdout. Exit code 0.
int print_kinds();

}  // namespace resbed
