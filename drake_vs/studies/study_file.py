"""What ``drake-vs study --config FILE`` reads: one or more Dask studies, and where to run."""

import dataclasses as dc
from pathlib import Path

from drake_vs.config.fields import check_fields
from drake_vs.config.yaml_layers import layer_yaml
from drake_vs.errors import ConfigError
from drake_vs.studies.dask_cluster import DaskConfig
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.rendered import RenderedStudy
from drake_vs.studies.robustness import RobustnessStudy
from drake_vs.studies.sweeps import yaml_texts


@dc.dataclass
class StudyFile:
    """A convergence-domain study, a robustness study and/or a rendered-camera study, and
    their Dask set-up."""

    # A convergence-domain study (docs/studies/domain.md); None to leave it out (give it,
    # robustness, or both).
    domain: DomainStudy | None = None
    # A robustness study (docs/studies/robustness.md); None to leave it out.
    robustness: RobustnessStudy | None = None
    # The rendered-camera study, analytic against rendered images
    # (docs/studies/rendered.md); None to leave it out.
    rendered: RenderedStudy | None = None
    # Where and how the studies run: a local Dask cluster by default, or a scheduler's.
    dask: DaskConfig = dc.field(default_factory=DaskConfig)

    def validate(self) -> None:
        """Raise ConfigError naming the first invalid field of either study or of dask,
        before either study runs."""
        check_fields(self)
        if self.domain is None and self.robustness is None and self.rendered is None:
            raise ConfigError("the study names no study: give domain:, robustness: and/or "
                              "rendered:")
        if self.domain is not None:
            self.domain.validate(prefix="domain.")
        if self.robustness is not None:
            self.robustness.validate(prefix="robustness.")
        if self.rendered is not None:
            self.rendered.validate(prefix="rendered.")
        self.dask.validate()


def load_study_file(*, filename: Path | None = None, data: str | list[str] | None = None,
                    defaults: StudyFile | None = None) -> StudyFile:
    """``defaults`` (an empty StudyFile if None), then a YAML file, then YAML texts, through
    ``yaml_load_typed``.

    Raises:
        ConfigError: for a missing file, an unknown field, a wrong type, an invalid value,
            or no study.
    """
    study = layer_yaml(StudyFile, defaults if defaults is not None else StudyFile(),
                       filename=filename, texts=yaml_texts(data),
                       what="study configuration")
    study.validate()
    return study
