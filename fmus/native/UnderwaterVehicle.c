/* The 6-DOF underwater vehicle (fmus/plant/UnderwaterVehicle.py, docs/plant.md): the
 * maths of vehicle.c behind the FMI variables of its pythonfmu twin. */
#include "UnderwaterVehicle_vars.h"
#include "maths.h"

typedef struct {
    VehicleSimulation sim;
} State;

#include "model.h"
#include "vehicle_parameters.h"

#include <string.h>

static void copy(double *to, const double *from, int n) { memcpy(to, from, (size_t)n * sizeof(double)); }

static void publish(Instance *in)
{
    const VehicleSimulation *s = &STATE(in)->sim;
    copy(R(in, eta), s->eta, 6);
    copy(R(in, nu), s->nu, 6);
    copy(R(in, eta_dot), s->eta_dot, 6);
    copy(R(in, nu_dot), s->nu_dot, 6);
    copy(R(in, eta_ddot), s->eta_ddot, 6);
}

int model_setup(Instance *in)
{
    VehicleParameters p;
    read_vehicle_parameters(in, &p);
    VehicleSimulation *s = &STATE(in)->sim;
    if (vehicle_init(&s->vehicle, &p, in->msg, sizeof in->msg) ||
        simulation_init(s, R(in, eta0), R(in, nu0), *R(in, h), in->msg, sizeof in->msg) ||
        simulation_set_inputs(s, R(in, tau), R(in, current), in->msg, sizeof in->msg))
        return -1;
    simulation_update_outputs(s);  /* the initial outputs see the initial inputs */
    publish(in);
    return 0;
}

int model_before_first_step(Instance *in)
{
    VehicleSimulation *s = &STATE(in)->sim;
    if (simulation_set_inputs(s, R(in, tau), R(in, current), in->msg, sizeof in->msg))
        return -1;
    simulation_update_outputs(s);  /* nu_dot, eta_ddot see the initial command */
    publish(in);
    return 0;
}

int model_step(Instance *in, double t, double H)
{
    (void)t;
    VehicleSimulation *s = &STATE(in)->sim;
    if (simulation_set_inputs(s, R(in, tau), R(in, current), in->msg, sizeof in->msg) ||
        simulation_step(s, H, in->msg, sizeof in->msg))
        return -1;
    publish(in);
    return 0;
}

void model_release(Instance *in) { (void)in; }

/* model exchange: the state x = (eta, nu) of eqs. (5) and (35), its derivative the outputs
 * eta_dot and nu_dot; the importer's integrator takes the place of RK4 (and of h) */
static void get_states(Instance *in, double *x) { copy(x, STATE(in)->sim.x, 12); }

static int set_states(Instance *in, const double *x)
{
    if (simulation_set_state(&STATE(in)->sim, x, in->msg, sizeof in->msg))
        return -1;
    publish(in);
    return 0;
}

static int inputs_set(Instance *in)
{
    VehicleSimulation *s = &STATE(in)->sim;
    if (simulation_set_inputs(s, R(in, tau), R(in, current), in->msg, sizeof in->msg))
        return -1;
    simulation_update_outputs(s);
    publish(in);
    return 0;
}

static void derivatives(Instance *in, double *dx)
{
    copy(dx, R(in, eta_dot), 6);
    copy(dx + 6, R(in, nu_dot), 6);
}

static const Continuous CONTINUOUS = {12, get_states, set_states, inputs_set, derivatives, NULL, NULL};

MODEL_ME(State, CONTINUOUS);
