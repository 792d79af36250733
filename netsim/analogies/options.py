"""The options of `netsim dual` read into what `netsim.analogies.dual.build` takes:
`--scale S` or `--scale DOMAIN=S ...` (a number, or a mapping domain -> S whose "*" is the
default), `--domains D1,D2` (the domains to convert). Bad text is an InputError (exit 2)."""
from __future__ import annotations

from ..errors import InputError


def parse_scales(texts):
    """`--scale` values (a list of texts, or None) as a float or {domain: S, "*": S}.

    ``["100"]`` is 100.0; ``["translational=100", "rotational=2"]`` is
    {"translational": 100.0, "rotational": 2.0}; ``["10", "rotational=2"]`` is
    {"*": 10.0, "rotational": 2.0}. Every scale must be a positive number."""
    from ..model.library import domains

    if not texts:
        return 1.0
    out = {}
    for text in texts:
        name, sep, value = str(text).rpartition("=")
        key = name.strip() if sep else "*"
        if sep and key not in domains():
            raise InputError(f"--scale {text}: '{key}' is no domain",
                             hint=f"domains: {', '.join(domains())}")
        if key in out:
            raise InputError(f"--scale {text}: the scale of {'every domain' if key == '*' else key}"
                             " is given twice")
        try:
            S = float(value)
        except ValueError:
            raise InputError(f"--scale {text}: not a number: {value!r}") from None
        if not S > 0:
            raise InputError(f"--scale {text}: must be positive")
        out[key] = S
    return out["*"] if list(out) == ["*"] else out


def parse_domains(text):
    """`--domains D1,D2` as a list of domain names (None when not given)."""
    from ..model.library import domains

    if text is None:
        return None
    names = [t.strip() for t in str(text).split(",") if t.strip()]
    bad = [n for n in names if n not in domains()]
    if bad or not names:
        raise InputError(f"--domains {text}: " + (f"'{bad[0]}' is no domain" if bad else "no domain named"),
                         hint=f"domains: {', '.join(d for d in domains() if d != 'electrical')}")
    if "electrical" in names:
        raise InputError(f"--domains {text}: electrical is what the others are converted into",
                         hint="name the domains to convert; --to DOMAIN converts an electrical network")
    return names
