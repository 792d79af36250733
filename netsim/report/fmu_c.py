"""The C source of an FMI 2.0 Model Exchange FMU of a linear state-space model
(`netsim fmu`): ẋ = A·x + B·v(t), y = C·x + D·v(t), v the inputs (a waveform compiled to C,
`netsim.report.fmu_waves`, or an FMU input variable), the waveforms' breakpoints as time
events.

Value references: the states 0..n-1, their derivatives n..2n-1, the outputs 2n..2n+p-1, the
FMU inputs after them (the order of the modelDescription's variables, `netsim.report.fmu_xml`).
The matrices are constants: the netlist's parameters are compiled in.
"""
from __future__ import annotations

from .fmu_waves import c_array, c_int_array, num

EVENT_RTOL = 2e-9      # an event this close (relative) to the time counts as reached: FMPy
                       # merges one within 1e-9 of a communication point and stops there

TEMPLATE = r"""/* @TITLE@
 *
 * An FMI 2.0 Model Exchange FMU written by netsim @VERSION@ (netsim fmu): the exact
 * reduced state-space model of the netlist @FILE@,
 *     dx/dt = A x + B v(t),    y = C x + D v(t),
 * with @COUNTS@ (the outputs: the netlist's probes).
 * The parameters are fixed: their values are compiled into A, B, C, D below:
@PARAMS@
 * Inputs: @INPUTS@
 * Time events: the waveforms' @NEV@ breakpoints in @STOP@ (at @NJ@ of them the
 * states jump by B dw: a drive's impulse dw delta(t - t_k), a displacement's jump).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define NS_GUID "@GUID@"
#define NS_NX @NX@
#define NS_NV @NV@
#define NS_NY @NY@
#define NS_NU @NU@
#define NS_NEV @NEV@
#define NS_NJ @NJ@               /* events where the states jump (a drive's impulse) */
#define NS_EVENT_RTOL @EVRTOL@

@MATRICES@
@EVENTS@
@WAVES@

typedef struct {
    fmi2CallbackFunctions cb;
    char *name;
    double time, tseg;          /* tseg: the time that chose the waveforms' pieces */
    double x[NS_NX + 1];
    double u[NS_NU + 1];        /* the FMU inputs */
    int iev;                    /* the next time event: NS_EVENTS[iev] */
    int ij;                     /* the next jump: at event NS_JUMP_AT[ij] */
    int logging;
} Model;

static void ns_log(Model *m, fmi2Status st, const char *msg) {
    if (m && m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, st,
                                       st == fmi2OK ? "logAll" : "logStatusError", "%s", msg);
}

static void ns_inputs(const Model *m, double *v) {
    double t = m->time, ts = m->iev < NS_NEV ? m->tseg : t;   /* beyond the last event: live */
    (void)t; (void)ts;
@INPUTCALLS@
}

static void ns_eval(const Model *m, double *dx, double *y) {
    double v[NS_NV + 1];
    int i, j;
    ns_inputs(m, v);
    if (dx) for (i = 0; i < NS_NX; i++) {
        double s = 0.0;
        for (j = 0; j < NS_NX; j++) s += NS_A[i * NS_NX + j] * m->x[j];
        for (j = 0; j < NS_NV; j++) s += NS_B[i * NS_NV + j] * v[j];
        dx[i] = s;
    }
    if (y) for (i = 0; i < NS_NY; i++) {
        double s = 0.0;
        for (j = 0; j < NS_NX; j++) s += NS_C[i * NS_NX + j] * m->x[j];
        for (j = 0; j < NS_NV; j++) s += NS_D[i * NS_NV + j] * v[j];
        y[i] = s;
    }
}

static int ns_events(Model *m) {     /* pass the events reached; the pieces at the time */
    double ts = m->time;
    int i, jumped = 0;
    while (m->iev < NS_NEV && NS_EVENTS[m->iev] <= m->time + NS_EVENT_RTOL * fabs(m->time)) {
        if (NS_EVENTS[m->iev] > ts) ts = NS_EVENTS[m->iev];
        while (m->ij < NS_NJ && NS_JUMP_AT[m->ij] <= m->iev) {   /* x(t+) = x(t-) + B dw */
            for (i = 0; i < NS_NX; i++) m->x[i] += NS_JUMP[m->ij * NS_NX + i];
            m->ij++;
            jumped = 1;
        }
        m->iev++;
    }
    m->tseg = ts;
    return jumped;
}

static void ns_start(Model *m) {
    int i;
    m->time = 0.0; m->tseg = 0.0; m->iev = 0; m->ij = 0;
    for (i = 0; i < NS_NX; i++) m->x[i] = NS_X0[i];
    for (i = 0; i < NS_NU; i++) m->u[i] = NS_U0[i];
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)n; (void)cat;
    ((Model *)c)->logging = on;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    Model *m;
    (void)resources; (void)visible;
    if (!cb || !name) return NULL;
    if (type != fmi2ModelExchange) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                   "this FMU is Model Exchange only");
        return NULL;
    }
    if (!guid || strcmp(guid, NS_GUID) != 0) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                   "the GUID does not match this FMU's");
        return NULL;
    }
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->name = (char *)malloc(strlen(name) + 1);
    if (!m->name) { free(m); return NULL; }
    strcpy(m->name, name);
    m->cb = *cb;
    m->logging = logging;
    ns_start(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Model *m = (Model *)c;
    if (!m) return;
    free(m->name);
    free(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    ((Model *)c)->time = start;
    ((Model *)c)->tseg = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    m->iev = 0;
    m->ij = 0;
    ns_events(m);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2Reset(fmi2Component c) { ns_start((Model *)c); return fmi2OK; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Model *m = (Model *)c;
    double dx[NS_NX + 1], y[NS_NY + 1];
    size_t k;
    ns_eval(m, dx, y);
    for (k = 0; k < nvr; k++) {
        fmi2ValueReference r = vr[k];
        if (r < NS_NX) value[k] = m->x[r];
        else if (r < 2 * NS_NX) value[k] = dx[r - NS_NX];
        else if (r < 2 * NS_NX + NS_NY) value[k] = y[r - 2 * NS_NX];
        else if (r < 2 * NS_NX + NS_NY + NS_NU) value[k] = m->u[r - 2 * NS_NX - NS_NY];
        else { ns_log(m, fmi2Error, "fmi2GetReal: unknown value reference"); return fmi2Error; }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t k;
    for (k = 0; k < nvr; k++) {
        fmi2ValueReference r = vr[k];
        if (r < NS_NX) m->x[r] = value[k];                  /* a start value */
        else if (r >= 2 * NS_NX + NS_NY && r < 2 * NS_NX + NS_NY + NS_NU)
            m->u[r - 2 * NS_NX - NS_NY] = value[k];
        else { ns_log(m, fmi2Error, "fmi2SetReal: not an input or a state"); return fmi2Error; }
    }
    return fmi2OK;
}

static fmi2Status ns_none(fmi2Component c, size_t nvr, const char *what) {
    if (nvr == 0) return fmi2OK;
    ns_log((Model *)c, fmi2Error, what);
    return fmi2Error;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no Integer variables");
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no Boolean variables");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no String variables");
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no Integer variables");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no Boolean variables");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String v[]) {
    (void)vr; (void)v; return ns_none(c, nvr, "this FMU has no String variables");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s; (void)n; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)s; (void)b; (void)n; ns_log((Model *)c, fmi2Error, "no FMU state"); return fmi2Error;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    ns_log((Model *)c, fmi2Error, "no directional derivatives");
    return fmi2Error;
}

/* ---- Model Exchange ---------------------------------------------------------------- */
fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Model *m = (Model *)c;
    int jumped = ns_events(m);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = jumped ? fmi2True : fmi2False;
    info->nextEventTimeDefined = m->iev < NS_NEV ? fmi2True : fmi2False;
    info->nextEventTime = m->iev < NS_NEV ? NS_EVENTS[m->iev] : 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminate) {
    (void)c; (void)noSetFMUStatePriorToCurrentPoint;
    *enterEventMode = fmi2False;
    *terminate = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) { ((Model *)c)->time = time; return fmi2OK; }

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    Model *m = (Model *)c;
    size_t i;
    if (nx != NS_NX) { ns_log(m, fmi2Error, "wrong number of states"); return fmi2Error; }
    for (i = 0; i < nx; i++) m->x[i] = x[i];
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real der[], size_t nx) {
    Model *m = (Model *)c;
    double dx[NS_NX + 1];
    size_t i;
    if (nx != NS_NX) { ns_log(m, fmi2Error, "wrong number of states"); return fmi2Error; }
    ns_eval(m, dx, NULL);
    for (i = 0; i < nx; i++) der[i] = dx[i];
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t ni) {
    (void)z; return ns_none(c, ni, "this FMU has no event indicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    Model *m = (Model *)c;
    size_t i;
    if (nx != NS_NX) { ns_log(m, fmi2Error, "wrong number of states"); return fmi2Error; }
    for (i = 0; i < nx; i++) x[i] = m->x[i];
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    size_t i;
    if (nx != NS_NX) { ns_log((Model *)c, fmi2Error, "wrong number of states"); return fmi2Error; }
    for (i = 0; i < nx; i++) x[i] = NS_NOMINAL[i];
    return fmi2OK;
}

/* ---- Co-Simulation: not provided ---------------------------------------------------- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr; (void)nvr; (void)order; (void)v; ns_log((Model *)c, fmi2Error, "Model Exchange only");
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real v[]) {
    (void)vr; (void)nvr; (void)order; (void)v; ns_log((Model *)c, fmi2Error, "Model Exchange only");
    return fmi2Error;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSet) {
    (void)t; (void)h; (void)noSet; ns_log((Model *)c, fmi2Error, "Model Exchange only");
    return fmi2Error;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c; (void)s; (void)v; return fmi2Error;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    (void)c; (void)s; (void)v; return fmi2Error;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c; (void)s; (void)v; return fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)c; (void)s; (void)v; return fmi2Error;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c; (void)s; (void)v; return fmi2Error;
}
"""


def _comment(text: str) -> str:
    """Text safe inside a C block comment."""
    return str(text).replace("*/", "* /").replace("\n", " ")


def _n(k: int, word: str) -> str:
    return f"{k} {word}" + ("" if k == 1 else "s")


def c_source(spec) -> str:
    """The C of an FMU (`netsim.report.fmu.FmuSpec`): the template filled in."""
    from .. import __version__

    nx, nv, ny = spec.A.shape[0], spec.B.shape[1], spec.C.shape[0]
    mats = "".join(c_array(name, M) for name, M in (
        ("NS_A", spec.A), ("NS_B", spec.B), ("NS_C", spec.C), ("NS_D", spec.D),
        ("NS_X0", spec.x0), ("NS_NOMINAL", spec.nominal), ("NS_U0", spec.u0)))
    calls = []
    for j, src in enumerate(spec.sources):
        if src.external is None:
            calls.append(f"    v[{j}] = {src.cfunc}(t, ts);")
        else:
            calls.append(f"    v[{j}] = m->u[{src.external}];")
    inputs = "; ".join(f"{s.name} ({s.label}, {s.unit}): "
                       + (f"FMU input '{s.name}'" if s.external is not None else s.how)
                       for s in spec.sources) or "none"
    params = "\n".join(f" *     {_comment(k)} = {_comment(v)}" for k, v in spec.parameters) or \
        " *     (none)"
    fill = {
        "@TITLE@": _comment(spec.title), "@VERSION@": __version__, "@FILE@": _comment(spec.file),
        "@COUNTS@": f"{_n(nx, 'state')}, {_n(nv, 'input')} and {_n(ny, 'output')}",
        "@NX@": str(nx), "@NV@": str(nv), "@NY@": str(ny), "@NU@": str(len(spec.u0)),
        "@NEV@": str(len(spec.events)), "@STOP@": f"(0, {spec.stop:g}] s" if spec.stop is not None else "t > 0", "@GUID@": spec.guid,
        "@EVRTOL@": num(EVENT_RTOL), "@PARAMS@": params, "@INPUTS@": _comment(inputs),
        "@MATRICES@": mats, "@NJ@": str(len(spec.jump_at)),
        "@EVENTS@": c_array("NS_EVENTS", spec.events) + c_int_array("NS_JUMP_AT", spec.jump_at)
        + c_array("NS_JUMP", spec.jumps),
        "@WAVES@": spec.waves_c, "@INPUTCALLS@": "\n".join(calls),
    }
    text = TEMPLATE
    for key, val in fill.items():
        text = text.replace(key, val)
    return text

