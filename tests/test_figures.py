"""report/figures.py: what every picture shares, and the output guard's view of it."""

from __future__ import annotations

import pytest

from eli_vib import __version__
from eli_vib.errors import UsageError
from eli_vib.files import guard_output

figures = pytest.importorskip("eli_vib.report.figures")
pytest.importorskip("matplotlib")


def _figure():
    fig = figures.new_figure(width=4, height=3)
    ax = fig.subplots()
    ax.plot([1.0, 2.0, 3.0], [3.0, 1.0, 2.0])
    ax.set_xlabel("frequency [Hz]")
    figures.stamp(fig, "a platform: a picture", "configs/x.yaml")
    return fig


def test_the_stamp_names_the_file_and_the_version():
    fig = _figure()
    texts = [t.get_text() for t in fig.texts]
    assert f"eli-vib {__version__}" in texts
    assert fig.get_suptitle() == "a platform: a picture\nconfigs/x.yaml"


@pytest.mark.parametrize("suffix", [".svg", ".png"])
def test_the_same_figure_gives_the_same_bytes(tmp_path, suffix):
    # matplotlib salts SVG ids with a fresh uuid4 and dates both formats
    # unless told otherwise: two drawings of one input must not differ
    a, b = tmp_path / f"a{suffix}", tmp_path / f"b{suffix}"
    figures.save(_figure(), a)
    figures.save(_figure(), b)
    assert a.read_bytes() == b.read_bytes()
    assert b"eli-vib" in a.read_bytes()[:4096]


def test_inline_svg_is_an_element_without_prolog():
    text = figures.svg_text(_figure())
    assert text.startswith("<svg") and text.rstrip().endswith("</svg>")
    assert figures.svg_text(_figure()) == text


def test_a_png_is_950_pixels_wide_at_the_default_width(tmp_path):
    import matplotlib.image

    fig = figures.new_figure()
    fig.subplots().plot([0, 1])
    out = figures.save(fig, tmp_path / "w.png")
    assert matplotlib.image.imread(out).shape[1] == round(9.5 * figures.PNG_DPI)


def test_a_wrong_suffix_is_refused():
    with pytest.raises(ValueError, match=r"must end in \.png or \.svg"):
        figures.plot_format("x.pdf")


def test_an_earlier_picture_may_be_replaced_another_file_not(tmp_path):
    ours = tmp_path / "ours.svg"
    figures.save(_figure(), ours)
    guard_output(str(ours), [], "--plot")  # no error: ours
    theirs = tmp_path / "theirs.svg"
    theirs.write_text('<?xml version="1.0"?><svg>a drawing of mine</svg>')
    with pytest.raises(UsageError, match="not an earlier"):
        guard_output(str(theirs), [], "--plot")
