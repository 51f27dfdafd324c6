"""docs/config.md is generated from TrainConfig's field docs: the committed file equals the generated text."""

import dataclasses

from zarm_envs.trainer.config import TrainConfig, field_docs
from zarm_envs.trainer.config_reference import DEFAULT_PATH, config_reference, main


def test_the_committed_config_reference_is_the_generated_one():
    assert DEFAULT_PATH.read_text() == config_reference(), \
        "docs/config.md is stale: run python -m zarm_envs.trainer.config_reference"


def test_every_field_has_a_row_with_its_flag_and_doc():
    text = config_reference()
    docs = field_docs(TrainConfig)
    for f in dataclasses.fields(TrainConfig):
        row = next(line for line in text.splitlines() if line.startswith(f"| `--{f.name.replace('_', '-')}` |"))
        assert " ".join(docs[f.name].split()).replace("|", "\\|")[:40] in row, f.name


def test_check_mode_reports_a_stale_file(tmp_path, capsys):
    stale = tmp_path / "config.md"
    stale.write_text("old\n")
    assert main(["--out", str(stale), "--check"]) == 1
    assert "is stale" in capsys.readouterr().err
    assert main(["--out", str(stale)]) == 0
    assert main(["--out", str(stale), "--check"]) == 0
