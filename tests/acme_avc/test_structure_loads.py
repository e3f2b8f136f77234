"""Load generators: 45 N step, spindle sine, the synthetic drilling profile."""
import numpy as np
import pytest

from acme_avc.structure import loads

FS_HZ = 5000.0


@pytest.fixture(scope='module')
def drilling():
    t = np.arange(0.0, 30.0, 1.0 / FS_HZ)
    return t, loads.synthetic_drilling(t)


def test_step_x():
    t = np.array([0.0, 0.099, 0.1, 1.0])
    forces = loads.step_x(t)
    assert forces.shape == (4, 3)
    np.testing.assert_array_equal(forces[:, 0], [0.0, 0.0, 45.0, 45.0])
    np.testing.assert_array_equal(forces[:, 1:], 0.0)
    assert loads.step_x(t, amplitude_n=6.0, t0_s=0.0)[0, 0] == 6.0


def test_spindle_sine_amplitude_and_frequency():
    t = np.arange(0.0, 2.0, 1.0 / FS_HZ)
    fx = loads.spindle_sine(t)[:, 0]
    assert np.max(np.abs(fx)) == pytest.approx(45.0, rel=1e-3)
    spectrum = np.abs(np.fft.rfft(fx))
    assert np.fft.rfftfreq(len(t), 1.0 / FS_HZ)[np.argmax(spectrum)] == pytest.approx(70.18, abs=0.5)
    assert loads.SPINDLE_NOMINAL_HZ == pytest.approx(83.33, abs=0.01)


def test_drilling_is_reproducible_and_seeded(drilling):
    t, forces = drilling
    np.testing.assert_array_equal(forces, loads.synthetic_drilling(t, seed=0))
    assert not np.allclose(forces, loads.synthetic_drilling(t, seed=1))


def test_drilling_shape_follows_the_measured_record(drilling):
    t, forces = drilling
    fx, fz = forces[:, 0], forces[:, 2]
    assert forces.shape == (len(t), 3)
    assert np.max(np.abs(fx)) == pytest.approx(45.0)
    np.testing.assert_array_equal(fz[t < 8.0], 700.0)          # the clamp offset all along
    assert np.all(fz >= 700.0)
    idle, free, cutting, after = (np.std(fx[(t >= a) & (t < b)]) for a, b in ((0, 4), (5, 7.5), (9, 23), (25.5, 30)))
    assert idle == 0.0 and after == 0.0
    assert cutting > 3.0 * free > 0.0


def test_drilling_spectrum_has_the_spindle_tone_and_harmonics(drilling):
    t, forces = drilling
    cutting = forces[(t >= 9.0) & (t < 23.0), 0]
    spectrum = np.abs(np.fft.rfft(cutting * np.hanning(len(cutting))))
    freqs = np.fft.rfftfreq(len(cutting), 1.0 / FS_HZ)

    def level(f_hz):
        return spectrum[np.abs(freqs - f_hz) < 1.5].max()

    floor = np.median(spectrum[(freqs > 20.0) & (freqs < 400.0)])
    assert freqs[np.argmax(spectrum)] == pytest.approx(70.18, abs=1.0)
    assert level(2 * 70.18) > 10 * floor and level(3 * 70.18) > 5 * floor
    assert floor > 0.0                                            # broadband content


def test_held_out_drilling_has_harmonics_the_feedforward_does_not_cancel():
    from acme_avc.cases import held_out_drilling

    case = held_out_drilling()[0]
    t = np.arange(int(14.0 * FS_HZ)) / FS_HZ
    cutting = case.load(t)[t >= 9.0, 0]
    spectrum = np.abs(np.fft.rfft(cutting * np.hanning(len(cutting))))
    freqs = np.fft.rfftfreq(len(cutting), 1.0 / FS_HZ)
    floor = np.median(spectrum[(freqs > 20.0) & (freqs < 400.0)])
    assert case.spindle_hz != pytest.approx(70.18, abs=1.0)
    assert spectrum[np.abs(freqs - 4 * case.spindle_hz) < 3.0].max() > 3 * floor  # smeared by the 2 % wander


@pytest.mark.parametrize('t, match', [
    (np.array([[0.0, 1.0]]), 'time vector t: 1-D'),
    (np.array([0.0, 1e-3, 3e-3]), 'uniformly spaced'),
    (np.arange(0.0, 1.0, 1e-2), 'sample rate > 800 Hz'),
])
def test_bad_time_vectors_are_refused(t, match):
    with pytest.raises(ValueError, match=match):
        loads.synthetic_drilling(t)


def test_bad_frequency_is_refused():
    with pytest.raises(ValueError, match='frequency_hz > 0'):
        loads.spindle_sine(np.zeros(3), frequency_hz=0.0)


def test_drilling_phases_out_of_order_are_refused():
    with pytest.raises(ValueError, match='drill_start_s <= engage_s'):
        loads.synthetic_drilling(np.arange(0.0, 1.0, 1e-3), drill_start_s=5.0, engage_s=2.0)
