"""Temporally correlated ("coloured") Gaussian exploration noise: power spectrum proportional to 1/f^beta.

beta = 0 is white noise (independent steps, baselines' Gaussian exploration), 1 pink, 2 red (close to a
random walk within an episode). Eberhard et al., "Pink Noise Is All You Need" (ICLR 2023), found coloured
noise explores better than white noise in off-policy continuous control. One sequence is drawn per episode,
over its T steps, in the frequency domain (random complex amplitudes scaled by f^(-beta/2), then an inverse
real FFT), and scaled so that every step has unit variance, as white noise does.
"""

from __future__ import annotations

import numpy as np


def colored_gaussian(beta: float, n_steps: int, dim: int, rng: np.random.Generator) -> np.ndarray:
    """(n_steps, dim) Gaussian noise, zero mean and unit variance per step, with spectrum 1/f^beta along time.

    Args:
        beta: Colour exponent (>= 0); 0 gives independent standard normal draws.
        n_steps: Sequence length (the episode's T).
        dim: Independent channels (the action size).
        rng: Source of randomness.
    """
    if not beta >= 0:
        raise ValueError(f"noise colour beta must be >= 0, got {beta}")
    if n_steps < 2 or beta == 0:
        return rng.standard_normal((n_steps, dim))
    freqs = np.fft.rfftfreq(n_steps)
    freqs[0] = freqs[1]  # the lowest resolvable frequency stands in for DC (a finite-variance sequence)
    amplitude = freqs ** (-beta / 2.0)
    real = rng.standard_normal((dim, freqs.size)) * amplitude
    imag = rng.standard_normal((dim, freqs.size)) * amplitude
    # The DC term (and the Nyquist term for even n) of a real signal has no imaginary part: give its real
    # part the variance of the whole complex amplitude instead.
    imag[:, 0] = 0.0
    real[:, 0] *= np.sqrt(2.0)
    if n_steps % 2 == 0:
        imag[:, -1] = 0.0
        real[:, -1] *= np.sqrt(2.0)
    series = np.fft.irfft(real + 1j * imag, n=n_steps, axis=1)
    return (series / _std_per_step(amplitude, n_steps)).T


def _std_per_step(amplitude: np.ndarray, n_steps: int) -> float:
    """Standard deviation of one step of ``irfft`` of the amplitudes above (the same at every step).

    A bin k in 1..K-1 and its mirrored negative frequency add 2 Re(X_k e^(i w_k t)), of variance 4 a_k^2; the
    DC and Nyquist bins (real, variance 2 a_k^2 after the sqrt(2) above) enter once. irfft divides by n.
    """
    weights = np.full(amplitude.size, 4.0)
    weights[0] = 2.0
    if n_steps % 2 == 0:
        weights[-1] = 2.0
    return float(np.sqrt(np.sum(weights * amplitude**2)) / n_steps)
