"""Raster maps read by their true values, and refused when built to exhaust memory or time."""

import numpy as np
import pytest
from PIL import Image

from drina.errors import InputError
from drina.world import raster
from drina.world.raster import occupied_rectangles, read_gray, read_ros_meta, rectangle_count


def grey_15_percent_dark(size=(4, 6)):
    """Grey values 15 % below white except one black pixel, and one in the dark half."""
    a = np.full(size, 0.85)
    a[0, 0] = 0.0
    a[1, 1] = 0.3
    return a


@pytest.mark.parametrize("kind", ["png16", "pgm16", "png8", "palette", "la", "rgba"])
def test_images_are_read_by_their_true_values(tmp_path, kind):
    a = grey_15_percent_dark()
    f = tmp_path / ("img.pgm" if kind == "pgm16" else "img.png")
    if kind in ("png16", "pgm16"):
        Image.fromarray((a * 65535).round().astype(np.uint16)).save(f)
    elif kind == "palette":
        Image.fromarray((a * 255).round().astype(np.uint8)).convert("P").save(f)
    elif kind == "la":
        Image.fromarray(np.dstack([(a * 255).round(), np.full(a.shape, 255)]).astype(np.uint8), "LA").save(f)
    elif kind == "rgba":
        rgb = np.repeat((a * 255).round()[..., None], 3, axis=2)
        Image.fromarray(np.dstack([rgb, np.full(a.shape, 255)]).astype(np.uint8), "RGBA").save(f)
    else:
        Image.fromarray((a * 255).round().astype(np.uint8)).save(f)
    g = read_gray(f, "map.image.file")
    assert g.shape == a.shape
    assert np.allclose(g, a * 255, atol=1.0), (kind, Image.open(f).mode, g)


def test_a_transparent_pixel_is_background(tmp_path):
    rgba = np.zeros((2, 2, 4), dtype=np.uint8)
    rgba[..., 3] = 255
    rgba[0, 0, 3] = 0  # black but fully transparent
    Image.fromarray(rgba, "RGBA").save(tmp_path / "a.png")
    assert read_gray(tmp_path / "a.png", "f").tolist() == [[255.0, 0.0], [0.0, 0.0]]


def test_too_many_pixels_are_refused_before_decoding(tmp_path, monkeypatch):
    Image.fromarray(np.zeros((30, 40), dtype=np.uint8)).save(tmp_path / "a.png")
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 1000)
    with pytest.raises(InputError, match=r"40 x 30 = 1.2e\+03 pixels, more than the 1e\+03 \(Pillow's MAX_IMAGE_PIXELS\)"):
        read_gray(tmp_path / "a.png", "map.image.file")
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", None)
    with pytest.raises(InputError, match="max_memory_gb = 1e-05"):
        read_gray(tmp_path / "a.png", "map.image.file", max_memory_gb=1e-5)


def test_rectangle_count_matches_the_rectangles():
    rng = np.random.default_rng(7)
    for _ in range(200):
        m = rng.random((rng.integers(1, 9), rng.integers(1, 9))) < rng.random()
        assert rectangle_count(m) == len(occupied_rectangles(m))


def test_a_checkerboard_is_refused(monkeypatch):
    board = (np.indices((60, 60)).sum(axis=0) % 2).astype(bool)
    monkeypatch.setattr(raster, "MAX_RECTANGLES", 1000)
    with pytest.raises(InputError, match="1800 obstacle rectangles, more than the 1000"):
        raster.mask_to_polygons(board, 1.0, (0.0, 0.0), field="map.image.file")
    stripes = np.zeros((60, 60), dtype=bool)
    stripes[:, ::2] = True
    assert len(raster.mask_to_polygons(stripes, 1.0, (0.0, 0.0))) == 30


def test_ros_meta_defaults_and_checks(tmp_path):
    f = tmp_path / "m.yaml"
    f.write_text("image: m.pgm\nresolution: 0.05\norigin: [1, 2, 0]\n")
    meta = read_ros_meta(f)
    assert (meta["mode"], meta["negate"], meta["occupied_thresh"], meta["free_thresh"]) == ("trinary", 0, 0.65, 0.196)
    f.write_text("image: m.pgm\nresolution: 0.05\norigin: [1, 2, 0]\nfree_thresh: 0.7\n")
    with pytest.raises(InputError, match=r"free_thresh \(0.7\) must be below occupied_thresh \(0.65\)") as err:
        read_ros_meta(f)
    assert err.value.file == str(f) and err.value.field == "map.ros_map"
