"""What a study kind's figures hook returns to the report: the files it wrote, each with its caption.

A hook (`StudyKindRecord.figures`) may return plain paths: an image shown on the page under its
file's stem. A `ReportFigure` gives a caption of its own, or marks a file written beside the page
and not shown on it (an exported mesh). This module imports no plotting library.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class ReportFigure:
    """One file a figures hook wrote into the report folder.

    `caption` is the heading (and alt text) the page shows it under; None means the file's stem.
    `on_page=False` is a file written beside the page and listed among the report's files, not
    embedded in it (the wear study's STL and VTU outsoles).
    """

    path: Path
    caption: str | None = None
    on_page: bool = True

    @property
    def title(self) -> str:
        return self.path.stem if self.caption is None else self.caption


def as_report_figure(item: ReportFigure | str | Path) -> ReportFigure:
    """A hook's item as a ReportFigure (a plain path is an image captioned by its stem)."""
    return item if isinstance(item, ReportFigure) else ReportFigure(Path(item))


def file_safe(text: str) -> str:
    """A run id as part of a file name: letters, digits and '-_.' only, at most 80 characters."""
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", text)[:80].lstrip(".")
    return safe or "run"
