/*
 * eepa_register_edem_implicit.cpp — `rolling_friction edem/implicit` with model eepa and
 * with LIGGGHTS' own normal models hooke, hooke/stiffness, hertz and edinburgh/stiffness
 * (wherever `edem` is registered), each with tangential off/no_history/history.
 */
#include "eepa_styles.h"

void EepaShim::register_edem_implicit_styles(Registered &registered)
{
    register_tangential_variants<EEPA, ROLLING_EDEM_IMPLICIT>(registered);
    register_tangential_variants<HOOKE, ROLLING_EDEM_IMPLICIT>(registered);
    register_tangential_variants<HOOKE_STIFFNESS, ROLLING_EDEM_IMPLICIT>(registered);
    register_tangential_variants<HERTZ, ROLLING_EDEM_IMPLICIT>(registered);
    register_tangential_variants<EDINBURGH_STIFFNESS, ROLLING_EDEM_IMPLICIT>(registered);
}
