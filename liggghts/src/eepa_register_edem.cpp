/*
 * eepa_register_edem.cpp — `rolling_friction edem` next to LIGGGHTS' own normal models
 * hooke, hooke/stiffness, hertz and edinburgh/stiffness, with every tangential model;
 * cohesion off, surface default.
 */
#include "eepa_styles.h"

void EepaShim::register_edem_styles(Registered &registered)
{
    register_tangential_variants<HOOKE, ROLLING_EDEM>(registered);
    register_tangential_variants<HOOKE_STIFFNESS, ROLLING_EDEM>(registered);
    register_tangential_variants<HERTZ, ROLLING_EDEM>(registered);
    register_tangential_variants<EDINBURGH_STIFFNESS, ROLLING_EDEM>(registered);
}
