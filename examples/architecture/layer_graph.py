"""Draw the layer-to-layer import graph of shoetrib into examples/architecture/layer_graph.png.

The layers are the table in ARCHITECTURE.md, and the imports are the walk that tests/test_architecture.py
checks (tests/import_walk.py: every import statement of every module, read with `ast`). The script imports
that walk rather than copying it, so the picture and the test see the same graph. Left: one box per layer,
bottom layer at the bottom, with an arrow from the importing layer to the imported one, labelled with the
number of module imports it carries (grey runs down, red runs up). Right: the same counts as a matrix.

    .venv/bin/python examples/architecture/layer_graph.py [OUTPUT.png]
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tests"))

from import_walk import ARCHITECTURE, import_graph, layer_edges, layer_of, read_layers  # noqa: E402

OUTPUT = Path(__file__).with_name("layer_graph.png")
BOX_HALF_WIDTH = 0.8
"""Where the arrows leave and reach the column of layer boxes (data units; the widest label fits inside)."""


def graph_data() -> tuple[list[str], Counter, list[int]]:
    """(layer names bottom first, (importing layer, imported layer) -> module imports, modules per layer)."""
    layers = read_layers(ARCHITECTURE.read_text(encoding="utf-8"))
    graph = import_graph()
    sizes = Counter(layer_of(module, layers) for module in graph)
    return [name for name, _ in layers], layer_edges(graph, layers), [sizes[i] for i in range(len(layers))]


def draw(path: Path = OUTPUT) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import FancyArrowPatch
    from matplotlib.path import Path as MplPath

    names, edges, sizes = graph_data()
    count = len(names)
    figure, (graph_axes, matrix_axes) = plt.subplots(1, 2, figsize=(15.0, 8.0),
                                                     gridspec_kw={"width_ratios": [1.15, 1.0]})
    for index, name in enumerate(names):
        graph_axes.text(0.0, index, f"{name} ({sizes[index]})", ha="center", va="center", fontsize=9,
                        bbox={"boxstyle": "round,pad=0.35", "facecolor": "#eef2f7", "edgecolor": "#556"})
    for (importer, imported), number in sorted(edges.items()):
        up = imported > importer
        side = 1.0 if up else -1.0  # downward arrows bend out to the left, upward ones to the right
        start, bulge = side * BOX_HALF_WIDTH, side * (0.15 + 0.3 * abs(imported - importer))
        # A quadratic Bezier from the importing box to the imported one; its apex, half way, carries the label.
        curve = MplPath([(start, importer), (start + bulge, (importer + imported) / 2), (start, imported)],
                        [MplPath.MOVETO, MplPath.CURVE3, MplPath.CURVE3])
        colour = "tab:red" if up else "0.6"
        graph_axes.add_patch(FancyArrowPatch(path=curve, arrowstyle="-|>", mutation_scale=8, color=colour,
                                             linewidth=0.5 + 0.3 * np.log2(number), shrinkA=0, shrinkB=6))
        graph_axes.text(start + bulge / 2, (importer + imported) / 2, str(number), fontsize=6.5, ha="center",
                        va="center", color="tab:red" if up else "0.15",
                        bbox={"boxstyle": "square,pad=0.05", "facecolor": "white", "edgecolor": "none", "alpha": 0.8})
    reach = BOX_HALF_WIDTH + (0.15 + 0.3 * (count - 1)) / 2 + 0.2
    graph_axes.set_xlim(-reach, reach)
    graph_axes.set_ylim(-0.7, count - 0.3)
    graph_axes.axis("off")
    graph_axes.set_title("layers, bottom first (modules); arrows: importer -> imported, module imports "
                         "(grey down, red up)", fontsize=9)
    matrix = np.zeros((count, count))
    for (importer, imported), number in edges.items():
        matrix[importer, imported] = number
    shown = np.where(matrix > 0, np.log10(np.maximum(matrix, 1.0)) + 0.3, np.nan)
    matrix_axes.imshow(shown, cmap="Greys", vmin=0.0, vmax=2.5, origin="lower")
    for (importer, imported), number in edges.items():
        up = imported > importer
        matrix_axes.text(imported, importer, str(number), ha="center", va="center", fontsize=7,
                         color="tab:red" if up else ("white" if number >= 20 else "black"),
                         fontweight="bold" if up else "normal")
    matrix_axes.plot([-0.5, count - 0.5], [-0.5, count - 0.5], color="tab:red", linewidth=0.6)
    matrix_axes.set_xticks(range(count), names, rotation=60, ha="right", fontsize=8)
    matrix_axes.set_yticks(range(count), names, fontsize=8)
    matrix_axes.set_xlabel("imported layer")
    matrix_axes.set_ylabel("importing layer")
    matrix_axes.set_title("module imports between layers: below the diagonal runs down, above it up", fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=80, bbox_inches="tight")
    plt.close(figure)
    return path


if __name__ == "__main__":
    print(f"wrote {draw(Path(sys.argv[1]) if len(sys.argv) > 1 else OUTPUT)}")
