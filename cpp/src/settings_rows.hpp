// The checks of one stage's settings struct from its rows of settings.def (issue 19: a
// setting's range is written once, there): each struct's validate() calls check_rows and adds
// only what no row states (nested structs, relations between members). Private.
#pragma once

#include "monaca/settings.hpp"

namespace monaca::detail {

/// SettingsError naming the setting and its range (or its choices) for the first member of
/// `s` outside what its row of settings.def allows, in the rows' order. Instantiated in
/// settings.cpp for every struct that has rows.
template <class Struct>
void check_rows(const Struct& s);

}  // namespace monaca::detail
