#pragma once
// The deck's YAML text -> one YAML tree, with the checks yaml-cpp does not make and errors at
// the place a mistake was made rather than where the parser gave up:
//  - a parse error caused by an unterminated quote, a '[' or '{' never closed, or a bracket
//    closed by the wrong kind, is reported where the quote or bracket opened, with the point
//    where the parser stopped (or the wrong closing bracket);
//  - a quoted string must end on the line where it starts (an unterminated quote otherwise
//    swallows the following lines silently);
//  - a second document (after '---') is an error: it would be ignored;
//  - a token that cannot start a value where the parser meets it (a deck that starts with ',')
//    is an error there, where yaml-cpp's LoadAll would loop forever;
//  - a key given twice in one map is an error naming both lines (yaml-cpp keeps the first).
// Every error is an InputError naming the file, the line and column, and the dotted key where
// there is one.
#include <yaml-cpp/yaml.h>

#include <string>

namespace peridot::config {

YAML::Node load_yaml_deck(const std::string& text, const std::string& file_name);

}  // namespace peridot::config
