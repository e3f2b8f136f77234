"""Spindle frequency from the nose accelerometer: a pneumatic drill has no speed signal.

:class:`SpindleTracker` is fed one sample per control period of the *disturbance estimate* (the
measured acceleration minus what the feedforward itself puts there, so the tone it cancels does not
vanish from the tracker's view) and estimates the spindle frequency in two stages:

- **acquisition**: every ``hop_s`` the spectrum of the last ``window_s`` (Hann window, zero-padded,
  peak interpolated on the log magnitude) is searched over ``band_hz``; a peak standing
  ``lock_ratio`` above the median level from half the band's low end to four times its high end,
  in three spectra in a row at the same frequency without fading (a tone holds its level; a mode
  struck by a step rings down), locks the tracker. If a peak at a half or a third of
  the strongest also stands out, that is the fundamental (the structure's resonances lift the 2nd
  and 3rd harmonics in the acceleration above the 1st). While locked the same spectrum, taken
  every fifth hop, watches for a jump: a stronger peak more than ``jump_hz`` away, twice in a row,
  re-locks there.
- **tracking**: a frequency-locked loop. The signal is demodulated by an oscillator at the estimate,
  low-passed (two poles at ``demod_hz``), and every ``fll_every_s`` the rotation of the demodulated
  phasor over the last ``fll_baseline`` intervals (the frequency error) corrects the estimate by
  ``fll_gain`` of it. A run-up or the slow
  wander of an air motor is followed; the tone's amplitude (the phasor's length) falling below
  ``unlock_fraction`` of its level at lock for ``unlock_s`` unlocks the tracker.

Costs a few complex multiplications per sample and one FFT per hop. SI units.
"""
import cmath
import math

import numpy as np

__all__ = ['SpindleTracker']


class SpindleTracker:
    """Spindle frequency estimator (see the module docstring).

    Parameters
    ----------
    dt_s : float
        Sample period, s.
    band_hz : (float, float)
        Range the spindle fundamental may take, Hz.
    window_s, hop_s : float
        Length of the acquisition spectrum and how often it is taken, s.
    lock_ratio : float
        Peak magnitude over the band's median magnitude needed to lock.
    jump_hz : float
        A stronger peak this far from the estimate re-locks (twice in a row).
    demod_hz, fll_every_s, fll_gain : float
        Demodulation low-pass corner (Hz), correction interval (s) and gain of the FLL.
    fll_baseline : int
        The phasor's rotation is measured over this many correction intervals (a longer baseline
        averages the noise down).
    unlock_fraction, unlock_s : float
        The demodulated amplitude below this fraction of its level at lock for this long unlocks.
    """

    def __init__(self, dt_s, band_hz=(45.0, 110.0), window_s=0.12, hop_s=0.02, lock_ratio=8.0, jump_hz=3.0,
                 demod_hz=10.0, fll_every_s=0.005, fll_baseline=4, fll_gain=0.08, unlock_fraction=0.05, unlock_s=0.3):
        self.dt_s = float(dt_s)
        low, high = (float(f) for f in band_hz)
        if not (0.0 < low < high < 0.5 / self.dt_s):
            raise ValueError(f'band_hz: 0 < low < high < Nyquist expected, got {band_hz!r}')
        self.band_hz = (low, high)
        self._n = max(16, int(round(window_s / self.dt_s)))
        self._hop = max(1, int(round(hop_s / self.dt_s)))
        self._nfft = 1 << int(math.ceil(math.log2(self._n * 3)))  # zero-padded ~3x, short enough for a 200 us period
        self._taper = np.hanning(self._n)
        freqs = np.fft.rfftfreq(self._nfft, self.dt_s)
        self._bins = np.flatnonzero((freqs >= low) & (freqs <= high))
        # The floor a tone must stand out of: a band wide enough that the tone's own main lobe
        # (+-2 / window_s) is a small part of it.
        self._floor_bins = np.flatnonzero((freqs >= 0.5 * low) & (freqs <= min(4.0 * high, 0.45 / self.dt_s)))
        self._df = freqs[1]
        self.lock_ratio = float(lock_ratio)
        self.jump_hz = float(jump_hz)
        self._lp = 1.0 - math.exp(-2.0 * math.pi * demod_hz * self.dt_s)
        self._fll_every = max(1, int(round(fll_every_s / self.dt_s)))
        self._baseline = max(1, int(fll_baseline))
        self.fll_gain = float(fll_gain)
        self.unlock_fraction = float(unlock_fraction)
        self._unlock_samples = max(1, int(round(unlock_s / self.dt_s)))
        self.reset()

    def reset(self):
        """Unlocked, empty buffer."""
        self._buffer = np.zeros(self._n)
        self._i = 0
        self._filled = 0
        self._since_hop = 0
        self.frequency_hz = math.nan
        self.locked = False
        self._jump_votes = 0
        self._candidate, self._confirmations = None, 0
        self._oscillator = 1.0 + 0j
        self._rotor = 1.0 + 0j
        self._z1 = self._z2 = 0j
        self._history = []
        self._since_fll = 0
        self._lock_level = 0.0
        self._quiet = 0
        self._count = 0

    # -- acquisition ------------------------------------------------------------------------------
    def _spectrum(self):
        data = np.concatenate([self._buffer[self._i:], self._buffer[:self._i]])
        data = (data - data.mean()) * self._taper
        return np.abs(np.fft.rfft(data, self._nfft))

    def _peak(self, magnitude, centre_bin, half_width_bins):
        """Interpolated (frequency, magnitude) of the largest bin within +-half_width of centre_bin."""
        lo = max(1, int(centre_bin - half_width_bins))
        hi = min(len(magnitude) - 2, int(centre_bin + half_width_bins))
        k = lo + int(np.argmax(magnitude[lo:hi + 1]))
        a, b, c = np.log(magnitude[k - 1:k + 2] + 1e-300)
        denominator = a - 2.0 * b + c
        shift = 0.5 * (a - c) / denominator if denominator < 0.0 else 0.0
        return (k + shift) * self._df, magnitude[k]

    def _acquire(self):
        magnitude = self._spectrum()
        band = magnitude[self._bins]
        floor = float(np.median(magnitude[self._floor_bins])) + 1e-300
        k = self._bins[int(np.argmax(band))]
        frequency, peak = self._peak(magnitude, k, 1)
        if peak < self.lock_ratio * floor:
            self._candidate, self._confirmations = None, 0
            return
        for divisor in (3, 2):
            candidate = frequency / divisor
            if candidate < self.band_hz[0]:
                continue
            sub_frequency, sub_peak = self._peak(magnitude, candidate / self._df, max(2, 1.0 / self._df))
            if sub_peak >= self.lock_ratio * floor and sub_peak >= 0.1 * peak:
                frequency, peak = sub_frequency, sub_peak
                break
        if not self.locked:
            # A tone holds its level; a struck mode rings down: lock only on a peak that stayed put
            # and did not fade over the last spectra.
            previous = self._candidate
            steady = previous is not None and abs(frequency - previous[0]) < 1.0 and peak >= 0.9 * previous[1]
            self._confirmations = self._confirmations + 1 if steady else 0
            self._candidate = (frequency, peak)
            if self._confirmations >= 2:
                self._lock(frequency)
                self._jump_votes = 0
            return
        if abs(frequency - self.frequency_hz) > self.jump_hz:
            here = self._peak(magnitude, self.frequency_hz / self._df, 1)[1]
            self._jump_votes = self._jump_votes + 1 if peak > 2.0 * here else 0
            if self._jump_votes >= 2:
                self._lock(frequency)
                self._jump_votes = 0
        else:
            self._jump_votes = 0

    def _lock(self, frequency_hz):
        self.locked = True
        self._set(frequency_hz)
        self._z1 = self._z2 = 0j
        self._history = []
        self._lock_level = 0.0
        self._quiet = 0
        self._since_fll = 0
        self._settle = 3 * int(round(1.0 / (self._lp / self.dt_s) / self.dt_s))

    def _set(self, frequency_hz):
        low, high = self.band_hz
        self.frequency_hz = float(min(max(frequency_hz, low), high))  # a Python float: used every sample
        self._rotor = cmath.exp(-2j * math.pi * self.frequency_hz * self.dt_s)

    # -- per sample -------------------------------------------------------------------------------
    def update(self, sample):
        """Feed one sample (m/s^2); returns the frequency estimate (Hz, NaN while unlocked)."""
        buffer, i = self._buffer, self._i
        buffer[i] = sample
        self._i = i + 1 if i + 1 < self._n else 0
        if self._filled < self._n:
            self._filled += 1
        self._since_hop += 1
        # Locked, the spectrum only watches for a jump: one in five hops is enough.
        if self._since_hop >= (5 * self._hop if self.locked else self._hop) and self._filled == self._n:
            self._since_hop = 0
            self._acquire()
        if self.locked:
            self._track(sample)
        return self.frequency_hz

    def _track(self, sample):
        self._oscillator *= self._rotor
        self._count += 1
        if self._count == 4096:
            self._count = 0
            self._oscillator /= abs(self._oscillator)
        lp = self._lp
        self._z1 += lp * (sample * self._oscillator - self._z1)
        self._z2 += lp * (self._z1 - self._z2)
        self._since_fll += 1
        if self._since_fll < self._fll_every:
            return
        self._since_fll = 0
        z = self._z2
        if self._settle > 0:
            self._settle -= self._fll_every
            return
        level = abs(z)
        # Phasors demodulated at the estimate of the time, brought to today's estimate.
        history = self._history
        history.append(z)
        if len(history) > self._baseline:
            old = history.pop(0)
            if level > 0.0 and old != 0j:
                # Demodulated by exp(-j w_hat t), the phasor turns at the frequency error w - w_hat.
                span_s = self._baseline * self._fll_every * self.dt_s
                error_hz = cmath.phase(z * old.conjugate()) / (2.0 * math.pi * span_s)
                self._set(self.frequency_hz + self.fll_gain * error_hz)
                # The older phasors were demodulated at the previous estimate: re-reference them.
                turn = cmath.exp(-2j * math.pi * self.fll_gain * error_hz * self._fll_every * self.dt_s)
                for i in range(len(history)):
                    history[i] *= turn ** (len(history) - i)
        self._lock_level = max(self._lock_level * (1.0 - self._fll_every * self.dt_s / 2.0), level)
        if level < self.unlock_fraction * self._lock_level:
            self._quiet += self._fll_every
            if self._quiet >= self._unlock_samples:
                self.locked = False
                self.frequency_hz = math.nan
                self._candidate, self._confirmations = None, 0
        else:
            self._quiet = 0
