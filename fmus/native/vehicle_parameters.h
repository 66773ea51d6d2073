/* vehicle_parameters.py: the vehicle's parameters from the FMI variables of a component
 * that declares them (the plant, the computed-torque controller's nominal model).
 * Included after model.h. */
#include <string.h>

static void read_vehicle_parameters(Instance *in, VehicleParameters *p)
{
    p->m = *R(in, m);
    memcpy(p->I, R(in, I), sizeof p->I);
    memcpy(p->r_g, R(in, r_g), sizeof p->r_g);
    memcpy(p->r_b, R(in, r_b), sizeof p->r_b);
    p->W = *R(in, W);
    p->B = *R(in, B);
    memcpy(p->added_mass, R(in, added_mass), sizeof p->added_mass);
    memcpy(p->D_lin, R(in, D_lin), sizeof p->D_lin);
    memcpy(p->D_quad, R(in, D_quad), sizeof p->D_quad);
    memcpy(p->I_prod, R(in, I_prod), sizeof p->I_prod);
    memcpy(p->added_mass_coupling, R(in, added_mass_coupling), sizeof p->added_mass_coupling);  /* row-major */
    memcpy(p->D_lin_coupling, R(in, D_lin_coupling), sizeof p->D_lin_coupling);
    memcpy(p->D_quad_coupling, R(in, D_quad_coupling), sizeof p->D_quad_coupling);
}
