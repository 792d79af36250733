"""Ride comfort of rail vehicles: Sperling's ride index Wz and ISO 2631-1 weighted RMS acceleration.

Both take a vertical acceleration in m/s² sampled at a constant rate.

Sperling's ride index (Sperling and Betzhold, 1956) weights each frequency component
of the acceleration, of peak amplitude ``a`` (cm/s²) at frequency ``f`` (Hz), as

    W = 0.896 · (a³ / f · F(f))^(1/10)

with the vertical frequency weighting ``F(f) = 0.325 f²`` (0.5–5.9 Hz), ``400 / f²``
(5.9–20 Hz), ``1`` (above 20 Hz), and sums the components as ``Wz = (Σ W_i¹⁰)^(1/10)``.
The components are the lines of the discrete Fourier transform of the signal (mean
removed). A component that does not fall on a line leaks into its neighbours, and the
sum of cubes is not conserved by leakage: analyse an integer number of periods of a
periodic excitation where possible.

ISO 2631-1:1997 (Annex A) defines the vertical weighting Wk as the product of four
filters: band-limiting high-pass (f1 = 0.4 Hz) and low-pass (f2 = 100 Hz), both
2nd-order Butterworth; acceleration–velocity transition (f3 = f4 = 12.5 Hz, Q4 = 0.63);
upward step (f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91). The weighted RMS is
computed in the frequency domain (the signal's DFT times |Wk|), exact for a signal
periodic in its record.
"""
from __future__ import annotations

import math

import numpy as np

#: Wk filter constants of ISO 2631-1:1997, Table A.2: f in Hz
WK = {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "q4": 0.63,
      "f5": 2.37, "q5": 0.91, "f6": 3.35, "q6": 0.91}

#: Sperling's comfort scale (upper bound of Wz, description)
SPERLING_SCALE = ((1.0, "just noticeable"), (2.0, "clearly noticeable"),
                  (2.5, "more pronounced but not unpleasant"),
                  (3.0, "strong, irregular, but still tolerable"), (3.25, "very irregular"),
                  (3.5, "extremely irregular, unpleasant, annoying"),
                  (4.0, "extremely unpleasant; prolonged exposure harmful"),
                  (math.inf, "dangerous"))

#: ISO 2631-1:1997 C.2.3 likely reactions (upper bound of a_w in m/s², description)
ISO_SCALE = ((0.315, "not uncomfortable"), (0.63, "a little uncomfortable"),
             (1.0, "fairly uncomfortable"), (1.6, "uncomfortable"),
             (2.5, "very uncomfortable"), (math.inf, "extremely uncomfortable"))


def sperling_weight(f) -> np.ndarray:
    """Sperling's vertical frequency weighting F(f) (f in Hz; 0 at f <= 0)."""
    f = np.asarray(f, dtype=float)
    out = np.where(f < 5.9, 0.325 * f ** 2, np.where(f < 20.0, 400.0 / np.maximum(f, 1e-12) ** 2, 1.0))
    return np.where(f > 0, out, 0.0)


def _spectrum(a, fs):
    """One-sided peak amplitudes and frequencies of the DFT lines of a (mean removed)."""
    a = np.asarray(a, dtype=float)
    n = a.size
    if n < 4:
        raise ValueError("a comfort index needs at least 4 samples")
    X = np.fft.rfft(a - a.mean())
    amp = 2.0 * np.abs(X) / n
    if n % 2 == 0:
        amp[-1] /= 2.0          # the Nyquist line is not doubled
    return np.fft.rfftfreq(n, 1.0 / fs), amp


def sperling_wz(a, fs: float, fmin: float = 0.5, fmax: float = 30.0) -> float:
    """Sperling's ride index Wz of a vertical acceleration a (m/s²) sampled at fs (Hz).

    Parameters
    ----------
    a : array_like
        Acceleration samples in m/s².
    fs : float
        Sampling rate in Hz.
    fmin, fmax : float
        Frequency range of the components summed (Sperling's formula holds in 0.5–30 Hz).

    Returns
    -------
    float
        ``Wz = 0.896 (Σ a_i³ F(f_i) / f_i)^(1/10)``, a_i the peak amplitude of line i in cm/s².
    """
    f, amp = _spectrum(a, fs)
    sel = (f >= fmin) & (f <= fmax) & (f > 0)
    a_cm = 100.0 * amp[sel]
    total = float(np.sum(a_cm ** 3 * sperling_weight(f[sel]) / f[sel]))
    return 0.896 * total ** 0.1 if total > 0 else 0.0


def sperling_component(amplitude: float, f: float) -> float:
    """Closed form W = 0.896 (a³/f F(f))^(1/10) of one sine of peak amplitude (m/s²) at f (Hz)."""
    a_cm = 100.0 * abs(amplitude)
    return 0.896 * (a_cm ** 3 / f * float(sperling_weight(f))) ** 0.1


def wk_response(f) -> np.ndarray:
    """Complex frequency response of the ISO 2631-1 Wk weighting at frequencies f (Hz)."""
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w = {k: 2 * np.pi * v for k, v in WK.items() if k.startswith("f")}
    with np.errstate(divide="ignore", invalid="ignore"):
        hp = s ** 2 / (s ** 2 + math.sqrt(2) * w["f1"] * s + w["f1"] ** 2)
        lp = 1.0 / (1.0 + math.sqrt(2) * s / w["f2"] + (s / w["f2"]) ** 2)
        tr = (1.0 + s / w["f3"]) / (1.0 + s / (WK["q4"] * w["f4"]) + (s / w["f4"]) ** 2)
        st = (1.0 + s / (WK["q5"] * w["f5"]) + (s / w["f5"]) ** 2) \
            / (1.0 + s / (WK["q6"] * w["f6"]) + (s / w["f6"]) ** 2) * (w["f5"] / w["f6"]) ** 2
    return hp * lp * tr * st


def wk(f) -> np.ndarray:
    """|Wk(f)|: the ISO 2631-1 vertical weighting factor at frequencies f (Hz)."""
    return np.abs(wk_response(f))


def iso2631_weighted(a, fs: float) -> np.ndarray:
    """The Wk-weighted acceleration time signal (circular filtering by DFT)."""
    a = np.asarray(a, dtype=float)
    X = np.fft.rfft(a)
    return np.fft.irfft(X * wk_response(np.fft.rfftfreq(a.size, 1.0 / fs)), a.size)


def iso2631_aw(a, fs: float) -> float:
    """ISO 2631-1 frequency-weighted RMS acceleration a_w (m/s²), vertical weighting Wk."""
    a = np.asarray(a, dtype=float)
    n = a.size
    if n < 4:
        raise ValueError("a comfort index needs at least 4 samples")
    X = np.fft.rfft(a)
    p = np.abs(X * wk(np.fft.rfftfreq(n, 1.0 / fs))) ** 2
    energy = p[0] + 2.0 * p[1:].sum() - (p[-1] if n % 2 == 0 else 0.0)
    return float(math.sqrt(energy) / n)


def describe(index: str, value: float) -> str:
    """The comfort class of a Sperling Wz (``index='sperling'``) or an ISO a_w (``'iso2631'``)."""
    scale = SPERLING_SCALE if index == "sperling" else ISO_SCALE
    for bound, text in scale:
        if value < bound:
            return text
    return scale[-1][1]


def sampling_rate(t) -> float:
    """The constant sampling rate of a time vector (Hz); ValueError when it is not uniform."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        raise ValueError("a comfort index needs at least 2 time samples")
    dt = np.diff(t)
    step = float(np.median(dt))
    # the last output sample may sit closer (the grid includes stop): ignore it
    core = dt[:-1] if dt.size > 1 else dt
    if step <= 0 or np.max(np.abs(core - step)) > 1e-6 * step + 1e-12:
        raise ValueError("a comfort index needs samples at a constant rate")
    return 1.0 / step


def metric_value(func: str, t, y) -> float:
    """The value of one metric function over samples y at times t."""
    y = np.asarray(y, float)
    if func in ("sperling", "iso2631"):
        t = np.asarray(t, float)
        if t.size > 2 and abs((t[-1] - t[-2]) - (t[1] - t[0])) > 1e-9 * (t[1] - t[0]):
            t, y = t[:-1], y[:-1]          # the grid's last sample (stop) may sit closer
        return (sperling_wz if func == "sperling" else iso2631_aw)(y, sampling_rate(t))
    return float({"rms": lambda: np.sqrt(np.mean(y * y)), "min": y.min, "max": y.max,
                  "peak": lambda: np.abs(y).max(), "mean": y.mean, "std": y.std,
                  "p2p": lambda: y.max() - y.min()}[func]())
