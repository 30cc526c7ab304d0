"""relayplan.maps: exact values on hand-built images, and the same grid
(digest) as relayctl on every map file shipped in examples/maps."""
import json
import os
import subprocess

import pytest

import relayplan
from conftest import EXAMPLES

# 3 x 2 image, file row 0 is the top: 0 (black), 205 (unknown grey), 254 / 255, 100, 128.
PIXELS = [[0, 205, 254], [255, 100, 128]]


def write_map(folder, pgm_pixels, extra=""):
    height, width = len(pgm_pixels), len(pgm_pixels[0])
    with open(os.path.join(folder, "tiny.pgm"), "wb") as f:
        f.write(b"P5\n# a comment\n%d %d\n255\n" % (width, height) + bytes(v for row in pgm_pixels for v in row))
    path = os.path.join(folder, "tiny.yaml")
    with open(path, "w") as f:
        f.write("image: tiny.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra)
    return path


def cells(grid):
    return [b - 256 if b > 127 else b for b in grid.data]


def relayctl_digest(path):
    out = subprocess.run([os.environ["RELAYCTL_BINARY"], "map", "info", "--map", path, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["digest"]


def test_trinary_values_rows_flipped(tmp_path):
    grid = relayplan.load_map(write_map(str(tmp_path), PIXELS))
    assert (grid.width, grid.height, grid.resolution_m) == (3, 2, 0.5)
    assert (grid.origin.x, grid.origin.y, grid.origin.yaw) == (1.0, -2.0, 0.0)
    # grid row 0 is the file's bottom row
    assert cells(grid) == [0, -1, -1, 100, -1, 0]


def test_negate_and_scale(tmp_path):
    negated = relayplan.load_map(write_map(str(tmp_path), PIXELS, "negate: 1\n"))
    assert cells(negated) == [100, -1, -1, 0, 100, 100]
    scaled = relayplan.load_map(write_map(str(tmp_path), PIXELS, "mode: scale\n"))
    assert cells(scaled) == [0, 89, 65, 100, 0, 0]


def test_digest_matches_relayctl_on_hand_built_map(tmp_path):
    for extra in ("", "negate: 1\n", "mode: scale\n", "mode: raw\n"):
        path = write_map(str(tmp_path), PIXELS, extra)
        assert relayplan.grid_digest(relayplan.load_map(path)) == relayctl_digest(path), extra


def test_png_grey_alpha_matches_relayctl(tmp_path):
    png = pytest.importorskip("png")
    rows = [[0, 255, 205, 0, 254, 128], [255, 255, 100, 255, 50, 255]]  # grey, alpha pairs
    with open(tmp_path / "tiny.png", "wb") as f:
        png.Writer(3, 2, greyscale=True, alpha=True, bitdepth=8).write(f, rows)
    path = tmp_path / "tiny.yaml"
    path.write_text("image: tiny.png\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                    "free_thresh: 0.196\n")
    grid = relayplan.load_map(str(path))
    assert grid.width == 3 and grid.height == 2
    assert relayplan.grid_digest(grid) == relayctl_digest(str(path))


@pytest.mark.parametrize("name", ["office.yaml", "willow-2010-02-18-0.10.yaml", "room-64-64-16.map"])
def test_shipped_maps_match_relayctl(name):
    path = os.path.join(EXAMPLES, "maps", name)
    assert relayplan.grid_digest(relayplan.load_map(path)) == relayctl_digest(path)


def test_office_map_is_the_default_map():
    # relayctl map export --default-map wrote it: the embedded map's digest.
    grid = relayplan.load_map(os.path.join(EXAMPLES, "maps", "office.yaml"))
    assert (grid.width, grid.height) == (229, 328)
    assert relayplan.grid_digest(grid) == "824261608a592d986bd4c4bfc2e9b950f28ededa9709968819c7a1f7b6ee6435"


def test_bad_files_raise_value_error_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="missing.yaml: cannot read"):
        relayplan.load_map(str(tmp_path / "missing.yaml"))
    (tmp_path / "bad.pgm").write_bytes(b"P7\n1 1\n255\n\0")
    with pytest.raises(ValueError, match="wrong magic number"):
        relayplan.load_map(str(tmp_path / "bad.pgm"), resolution=0.1)
    (tmp_path / "short.pgm").write_bytes(b"P5\n4 4\n255\n\0\0")
    with pytest.raises(ValueError, match="truncated"):
        relayplan.load_map(str(tmp_path / "short.pgm"), resolution=0.1)
    (tmp_path / "nores.yaml").write_text("image: x.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="missing key 'resolution'"):
        relayplan.load_map(str(tmp_path / "nores.yaml"))
