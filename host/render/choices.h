// choices.h - a Choice parameter's values listed once: the enum the code compares and the names
// the registry shows users (and checks values against) expand from the same list, in its order,
// so that `structure` means one thing to the code and to the user:
//     #define CS_FRUITS(X) X(Apple, "apple") X(Pear, "pear")
//     CS_CHOICES(Fruit, CS_FRUITS)   // enum class Fruit { Apple, Pear }, choice_names(Fruit)
// The parameter table takes the names (choice_param("fruit", Fruit::Apple, "...")), and an
// integrator reads the value typed: ctx.param_enum<Fruit>("fruit"), which throws a logic_error
// at the first read when the table's choices are not the enum's names in its order.
#pragma once
#include <string>
#include <vector>

#define CS_CHOICE_ENUM_(name, text) name,
#define CS_CHOICE_TEXT_(name, text) text,
#define CS_CHOICES(Enum, LIST)                                                                   \
    enum class Enum { LIST(CS_CHOICE_ENUM_) };                                                    \
    inline std::vector<std::string> choice_names(Enum) { return {LIST(CS_CHOICE_TEXT_)}; }
