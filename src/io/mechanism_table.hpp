#pragma once
// The mechanism file's reader on an already parsed TOML table (io-internal: it names toml++, which only
// src/io compiles). io::MechanismDocument keeps the table of a file, changes values in it by key path and
// validates it again here, so that a changed document gets the very checks and messages of a file.
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/mechanism.hpp"

namespace equibal::io {

// The TOML of a mechanism file, parsed; a syntax error is an InputError "<source>:<line>:<column>: ...".
toml::table parse_mechanism_toml(std::string_view toml_text, const std::string& source);

// parse_problem()'s checks on a parsed table: every InputError of parse_problem, named by `source`.
Problem problem_from_table(const toml::table& root, const std::string& source, const std::string& fallback_name);

// The name a problem gets without a `name` key: the stem of `source`, or "mechanism".
std::string default_problem_name(const std::string& source);

}  // namespace equibal::io
