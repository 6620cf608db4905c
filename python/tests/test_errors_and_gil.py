"""Bad input raises InputError (a ValueError) naming the keyword as the
caller wrote it; no panic crosses into Python; long calls release the GIL."""

import threading
import time

import pytest

import bridgebump as bb


@pytest.mark.parametrize(
    "call,needle",
    [
        (lambda: bb.run(speed_kmh="fast"), "speed_kmh"),
        (lambda: bb.run(sped_kmh=3), "did you mean 'speed_kmh'"),
        (lambda: bb.run(speed_m_s=-3), "speed_m_s"),
        (lambda: bb.run(params={"k3": -1}), "params['k3']"),
        (lambda: bb.run(params={"k3": 1e308}), "params['k3']"),
        (lambda: bb.run(approach="slab", slab_length_m=-1), "slab_length_m"),
        (lambda: bb.run(approach="ramp"), "approach"),
        (lambda: bb.run(vehicle="bike"), "vehicle"),
        (lambda: bb.run(dt_s=float("nan")), "dt_s"),
        (lambda: bb.run(step_m=[1, 2]), "step_m"),
        (lambda: bb.run(profile="no-such-file.erd"), "no-such-file.erd"),
        (lambda: bb.allowable(step_m=0.01), "step_m"),
        (lambda: bb.allowable(mtvv_limit_m_s2=-1), "mtvv_limit_m_s2"),
        (lambda: bb.sweep(speeds="1:2:x"), "speeds"),
        (lambda: bb.sweep(speeds=[10], speeds_kmh=[50]), "speeds_kmh"),
        (lambda: bb.sweep(steps=[0.01], allowable=True), "allowable"),
        (lambda: bb.sweep(threads=0), "threads"),
        (lambda: bb.iri("no-such.erd"), "no-such.erd"),
        (lambda: bb.iri("x.erd", segmnt="10m"), "did you mean 'segment'"),
        (lambda: bb.assess("x.erd", joint=1, settlement_rate="-5mm/yr"), "settlement_rate"),
        (lambda: bb.assess("x.erd", joint=1, window=-3), "window"),
        (lambda: bb.assess("x.erd", joint=1, speeds_kmh="a,b"), "speeds_kmh"),
        (lambda: bb.assess("x.erd", joint=1, vehicles=["five-dof", "tank"]), "vehicles"),
        (lambda: bb.assess("x.erd", joint=[]), "joint"),
        (lambda: bb.assess_many("no-such.csv"), "no-such.csv"),
        (lambda: bb.assess_many(42), "manifest"),
    ],
)
def test_input_error_names_the_keyword(call, needle):
    with pytest.raises(bb.InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    msg = str(e.value)
    assert needle in msg, msg
    assert "--" not in msg.split(":")[0], msg  # the keyword, not a flag
    assert "\n" not in msg


def test_type_error_for_values_of_no_kind():
    with pytest.raises(TypeError, match="speed_kmh"):
        bb.run(speed_kmh=object())


def _slow():
    # About 0.2 s of solver time: a long record over a rough road.
    return bb.run(history=False, duration_s=300, roughness="C", seed=1, dt_s=0.0005)


def _ticks_during(call):
    """How many times a Python thread that wakes every millisecond ran while
    `call` was inside its one C or Rust call. A call that holds the GIL lets
    it run at most once (if the interpreter switched just before the call);
    a call that releases it lets it run about once a millisecond."""
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    call()
    t1 = time.perf_counter()
    stop.set()
    t.join()
    return sum(1 for x in ticks if t0 < x < t1), t1 - t0


def test_a_simulation_releases_the_gil():
    # The control: a sort of floats is one C call that holds the GIL
    # throughout, so the ticker cannot run inside it. This shows the count
    # tells the two apart on this machine; no timing threshold is involved.
    data = [((i * 7919) % 1000003) * 0.5 for i in range(1_000_000)]
    held, held_s = _ticks_during(lambda: sorted(data))
    assert held <= 3, (held, held_s)
    released, released_s = _ticks_during(_slow)
    # The ticker wakes every millisecond of a call of about 0.2 s; twenty
    # wakes is what even a busy single core gives a sleeping thread.
    assert released >= 20, (released, released_s)


def _warned(call):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        call()
    return [str(w.message) for w in caught if issubclass(w.category, bb.BridgebumpWarning)]


def test_warnings_name_the_keyword_not_the_flag(work):
    import os

    said = _warned(lambda: bb.run(speed_m_s=150, history=False))
    assert any("a plain speed_m_s is m/s" in m and "speed_kmh 120" in m for m in said), said
    old = os.getcwd()
    os.chdir(work)
    try:
        # 25 reads as metres: the warning says how to write feet, by keyword.
        said += _warned(lambda: bb.iri("sample_profile.erd", continuous=25))
    finally:
        os.chdir(old)
    assert any(m.startswith("continuous 25 reads as 25 m") for m in said), said
    for m in said:
        assert "`" not in m and "--" not in m, m
