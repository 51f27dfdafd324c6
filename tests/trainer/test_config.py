"""TrainConfig.validate refuses every out-of-range value with a message that names it."""

import math

import pytest

from zarm_envs.trainer import ConfigError, TrainConfig


@pytest.mark.parametrize(("field", "value", "message"), [
    ("priority_eps", -1.0, "priority_eps must be > 0, got -1.0"),
    ("priority_eps", 0.0, "priority_eps must be > 0, got 0.0"),  # one zero TD error would zero every IS weight
    ("lr_critic", 0.0, "lr_critic must be > 0"),
    ("lr_actor", math.nan, "lr_actor must be > 0, got nan"),
    ("norm_eps", 0.0, "norm_eps must be > 0"),
    ("norm_clip", -5.0, "norm_clip must be > 0"),
    ("clip_obs", -1.0, "clip_obs must be > 0"),
    ("td3_noise_clip", -0.5, "td3_noise_clip must be >= 0"),
    ("td3_target_noise", -0.1, "td3_target_noise must be >= 0"),
    ("noise_eps", -0.2, "noise_eps must be >= 0"),
    ("action_l2", -1.0, "action_l2 must be >= 0"),
    ("random_eps", -0.5, r"random_eps must lie in \[0, 1\] \(or be -1 for the default\), got -0.5"),
    ("random_eps", 1.5, r"random_eps must lie in \[0, 1\]"),
    ("alpha", -0.3, r"alpha must be >= 0 \(or -1 for the default\), got -0.3"),
    ("stop_success", 1.2, r"stop_success must lie in \[0, 1\]"),
])
def test_out_of_range_values_are_refused_by_name(field, value, message):
    with pytest.raises(ConfigError, match=message):
        TrainConfig(**{field: value}).validate()


def test_the_defaults_and_the_documented_sentinels_are_accepted():
    TrainConfig().validate()
    TrainConfig(random_eps=-1, alpha=-1).validate()
    TrainConfig(random_eps=0.0, alpha=0.0, stop_success=0.9, td3_noise_clip=0.0, action_l2=0.0).validate()


def test_every_preset_names_fields_with_valid_values_and_differs_from_the_defaults():
    import dataclasses

    from zarm_envs.trainer.config import PRESETS, preset_values

    names = {f.name for f in dataclasses.fields(TrainConfig)}
    defaults = dataclasses.asdict(TrainConfig())
    for name in PRESETS:
        values = preset_values(name)
        assert set(values) <= names, name
        TrainConfig(**values).validate()
        assert all(defaults[key] != value for key, value in values.items()), name  # no field restates a default
        values.clear()
        assert PRESETS[name], "preset_values must return a copy"
    with pytest.raises(ConfigError, match="unknown preset 'nope'; choose one of drlib"):
        preset_values("nope")
