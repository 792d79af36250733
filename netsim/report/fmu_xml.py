"""The modelDescription.xml of a netsim FMU (FMI 2.0, Model Exchange): its variables with
their value references and units, the model structure (outputs, derivatives, initial
unknowns with their dependencies, from the nonzeros of A, B, C, D) and the default
experiment (the netlist's transient).

Variables, in this order (their value references count from 0, their indices from 1):
``state[1..n]`` (the continuous states, start = the transient's consistent start),
``der(state[i])``, the outputs (the probes, named as netsim writes them: ``v(body)``), and
the FMU inputs (named by their sources).
"""
from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

import numpy as np

from .fmu_waves import num


def _deps(row_x, row_u, ext_index) -> str:
    """The 1-based indices of the states (row_x nonzero) and FMU inputs (row_u nonzero at
    an external column) that a row depends on."""
    idx = [i + 1 for i in np.flatnonzero(row_x)]
    idx += [ext_index[j] for j in np.flatnonzero(row_u) if j in ext_index]
    return " ".join(str(i) for i in sorted(idx))


def model_description(spec) -> str:
    """The XML text (UTF-8) of `spec` (`netsim.report.fmu.FmuSpec`)."""
    from .. import __version__

    nx, ny = spec.A.shape[0], spec.C.shape[0]
    ext = [s for s in spec.sources if s.external is not None]
    first_in = 2 * nx + ny + 1                       # index of the first FMU input
    ext_index = {j: first_in + s.external for j, s in enumerate(spec.sources)
                 if s.external is not None}
    units = sorted({u for u in list(spec.output_units) + [s.unit for s in ext] if u})
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           f'<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(spec.name)}'
           f' guid={quoteattr(spec.guid)} description={quoteattr(spec.title)}'
           f' generationTool={quoteattr("netsim " + __version__)}'
           ' variableNamingConvention="flat" numberOfEventIndicators="0">',
           f'  <!-- {escape(_nodash(spec.note))} -->',
           f'  <ModelExchange modelIdentifier={quoteattr(spec.identifier)}'
           ' needsExecutionTool="false" completedIntegratorStepNotNeeded="true"'
           ' canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true"'
           ' canGetAndSetFMUstate="false" canSerializeFMUstate="false"'
           ' providesDirectionalDerivative="false">',
           '    <SourceFiles>',
           f'      <File name={quoteattr(spec.identifier + ".c")}/>',
           '    </SourceFiles>',
           '  </ModelExchange>']
    if units:
        out.append('  <UnitDefinitions>')
        out += [f'    <Unit name={quoteattr(u)}/>' for u in units]
        out.append('  </UnitDefinitions>')
    out += ['  <LogCategories>', '    <Category name="logStatusError"/>',
            '    <Category name="logAll"/>', '  </LogCategories>',
            '  <DefaultExperiment startTime="0.0"/>' if spec.stop is None else
            f'  <DefaultExperiment startTime="0.0" stopTime="{num(spec.stop)}"'
            f' tolerance="{num(spec.rtol)}" stepSize="{num(spec.step)}"/>',
            '  <ModelVariables>']
    vr = 0
    for i in range(nx):
        out.append(_var(f"state[{i + 1}]", vr, "local", "continuous", "exact",
                        f"state {i + 1} of the reduced model", start=spec.x0[i]))
        vr += 1
    for i in range(nx):
        out.append(_var(f"der(state[{i + 1}])", vr, "local", "continuous", None,
                        f"time derivative of state {i + 1}", derivative=i + 1))
        vr += 1
    for name, unit, what in zip(spec.outputs, spec.output_units, spec.output_notes):
        out.append(_var(name, vr, "output", "continuous", None, what, unit=unit))
        vr += 1
    for s in ext:
        out.append(_var(s.name, vr, "input", "continuous", None,
                        f"{s.label}: the drive of source {s.name}", unit=s.unit,
                        start=spec.u0[s.external]))
        vr += 1
    out += ['  </ModelVariables>', '  <ModelStructure>']
    B, C, D = spec.B, spec.C, spec.D
    outs = [(2 * nx + p + 1, _deps(C[p], D[p], ext_index)) for p in range(ny)]
    ders = [(nx + i + 1, _deps(spec.A[i], B[i], ext_index)) for i in range(nx)]
    if outs:
        out.append('    <Outputs>')
        out += [f'      <Unknown index="{k}" dependencies="{d}"/>' for k, d in outs]
        out.append('    </Outputs>')
    if ders:
        out.append('    <Derivatives>')
        out += [f'      <Unknown index="{k}" dependencies="{d}"/>' for k, d in ders]
        out.append('    </Derivatives>')
    if outs or ders:
        out.append('    <InitialUnknowns>')
        out += [f'      <Unknown index="{k}" dependencies="{d}"/>' for k, d in ders + outs]
        out.append('    </InitialUnknowns>')
    out += ['  </ModelStructure>', '</fmiModelDescription>', '']
    return "\n".join(out)


def _nodash(text: str) -> str:
    """Text safe inside an XML comment (no '--')."""
    text = str(text)
    while "--" in text:
        text = text.replace("--", "- -")
    return text


def _var(name, vr, causality, variability, initial, description, *, unit=None, start=None,
         derivative=None) -> str:
    attrs = (f'name={quoteattr(name)} valueReference="{vr}" causality="{causality}"'
             f' variability="{variability}"' + (f' initial="{initial}"' if initial else "")
             + f' description={quoteattr(description)}')
    real = []
    if unit:
        real.append(f'unit={quoteattr(unit)}')
    if derivative is not None:
        real.append(f'derivative="{derivative}"')
    if start is not None:
        real.append(f'start="{num(start)}"')
    return f'    <ScalarVariable {attrs}>\n      <Real {" ".join(real)}/>\n    </ScalarVariable>'
