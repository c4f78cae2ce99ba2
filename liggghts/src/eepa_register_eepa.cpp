/*
 * eepa_register_eepa.cpp — `model eepa` with every tangential model (off, no_history,
 * history) and rolling model (off, cdt, epsd, epsd2, edem); cohesion off, surface default.
 * A unit of its own only so that the instantiations compile in parallel.
 */
#include "eepa_styles.h"

void EepaShim::register_eepa_styles(Registered &registered)
{
    register_tangential_variants<EEPA, ROLLING_OFF>(registered);
    register_tangential_variants<EEPA, ROLLING_CDT>(registered);
    register_tangential_variants<EEPA, ROLLING_EPSD>(registered);
    register_tangential_variants<EEPA, ROLLING_EPSD2>(registered);
    register_tangential_variants<EEPA, ROLLING_EDEM>(registered);
}
