// choices.h - a Choice parameter's values listed once: the enum the code compares and the names
// the registry shows users (and checks values against) expand from the same list, in its order,
// so that `structure` means one thing to the code and to the user:
//     #define MAP_STRUCTURES(X) X(Grid, "grid") X(KdTree, "kdtree")
//     CS_CHOICES(MapStructure, MAP_STRUCTURES)   // enum class MapStructure, choice_names(MapStructure)
// The parameter table takes the names (choice_names(MapStructure{})), and an integrator reads the
// value typed: ctx.param_enum<MapStructure>("structure") (algorithms.h checks that the table's
// choices are the enum's).
#pragma once
#include <string>
#include <vector>

#define CS_CHOICE_ENUM_(name, text) name,
#define CS_CHOICE_TEXT_(name, text) text,
#define CS_CHOICES(Enum, LIST)                                                                   \
    enum class Enum { LIST(CS_CHOICE_ENUM_) };                                                    \
    inline std::vector<std::string> choice_names(Enum) { return {LIST(CS_CHOICE_TEXT_)}; }
