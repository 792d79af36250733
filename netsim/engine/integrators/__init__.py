"""The transient integrators, one module per method (as scipy's integrate/_ivp):

- `ode`: the reduced ODE ẏ = A·y + Σ B_k u⁽ᵏ⁾ with scipy's solve_ivp (dop853, radau, bdf, lsoda);
- `expo`: the same ODE integrated exponentially (small networks, `auto`'s first choice);
- `sparse`: the base of the sparse steppers on E·ẋ + G·x = B·u (large index-1 networks),
  with `trapezoid` and `radau5` its two schemes, `linsolve` their sparse solves and
  `fpenv` the subnormal flushing they run under;
- `segments`: the one loop all of them plug into: integrate a smooth stretch between source
  breakpoints, apply the jump (or restart) the inputs cause there, go on.

Which method a run uses, and why: the method table in `netsim.engine.transient`.
"""
