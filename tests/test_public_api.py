"""The top-level names users and scripts rely on all resolve."""

import drake_dmp


def test_every_public_name_resolves():
    assert set(drake_dmp.__all__) == set(drake_dmp._EXPORTS)
    for name in drake_dmp.__all__:
        assert getattr(drake_dmp, name) is not None, name


def test_fit_rollout_save_load_round_trip(tmp_path):
    from drake_dmp.demonstrations.thesis import thesis_demo

    model = drake_dmp.fit(thesis_demo("nonlinear"), n_basis=100)
    traj = model.rollout(start=[0, 0, 0], goal=[1, 1, 1], duration=2.0, samples=300)
    assert traj.t[-1] == 2.0 and traj.positions.shape == (300, 3)
    assert abs(traj.positions[-1] - 1.0).max() < 1e-2
    path = model.save(tmp_path / "model.json")
    again = drake_dmp.load(path).rollout(start=[0, 0, 0], goal=[1, 1, 1], duration=2.0, samples=300)
    assert abs(again.positions - traj.positions).max() < 1e-12
