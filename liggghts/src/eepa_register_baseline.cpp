/*
 * eepa_register_baseline.cpp — for measuring the cost of the Rust call path only: LIGGGHTS'
 * own edinburgh/stiffness compiled as a specialisation with the plugin's flags (the "same law
 * written inline in C++"), registered only when EEPA_LIGGGHTS_INLINE_BASELINE=1 is set.
 * Debian's library runs edinburgh/stiffness with tangential history through its generic,
 * runtime-composed path, which is slower than either.
 */
#include <cstdlib>
#include <cstring>

#include "eepa_styles.h"

void EepaShim::register_inline_baseline(Registered &registered)
{
    const char *wanted = std::getenv("EEPA_LIGGGHTS_INLINE_BASELINE");
    if (!wanted || std::strcmp(wanted, "1") != 0) return;
    register_combination<EDINBURGH_STIFFNESS, TANGENTIAL_HISTORY, ROLLING_OFF>(registered);
    register_combination<EDINBURGH_STIFFNESS, TANGENTIAL_HISTORY, ROLLING_CDT>(registered);
}
