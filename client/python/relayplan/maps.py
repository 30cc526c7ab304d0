"""Maps as relayplan.v1.OccupancyGrid messages, and their digest.

load_map(path) reads a ROS map_server YAML (with its PGM or PNG image), a
bare PGM/PNG (give `resolution`), or a MovingAI `.map`, and returns exactly
the grid relayctl and the server would build from the same file (same
values, same digest): ROS1 map_server's rules (core/grid/map_loader.h):
occ = (255 - average) / 255, compared with occupied_thresh / free_thresh as
doubles, modes trinary, scale and raw, `negate`; image row 0 is the top of
the map (grid row height - 1).

PGM (P5 / P2, maxval up to 65535) is read in pure Python; PNG needs Debian's
python3-png (pypng) or python3-pil. Errors are ValueError("<file>: reason").
"""
import hashlib
import os
import struct

from relayplan._protos import grid_pb2

DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.196
DEFAULT_MOVINGAI_RESOLUTION = 0.2


def grid_digest(grid):
    """SHA-256 of a grid as DESIGN.md "Digest" defines it (64 lowercase hex digits)."""
    header = b"relayplan-grid-v1" + struct.pack("<II", grid.width, grid.height) + struct.pack(
        "<dddd", grid.resolution_m, grid.origin.x, grid.origin.y, grid.origin.yaw)
    return hashlib.sha256(header + grid.data).hexdigest()


def parse_ros_yaml(text, name="map.yaml"):
    """The keys of a ROS map YAML as a dict (flat `key: value`, `origin: [x, y, yaw]`)."""
    values = {}
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or ":" not in line:
            continue
        key, value = line.split(":", 1)
        values[key.strip()] = value.strip().strip("'\"")
    meta = {"negate": False, "occupied_thresh": DEFAULT_OCCUPIED_THRESH, "free_thresh": DEFAULT_FREE_THRESH,
            "mode": "trinary"}
    for key in ("image", "resolution", "origin"):
        if key not in values:
            raise ValueError(f"{name}: missing key '{key}'")
    meta["image"] = values["image"]
    try:
        meta["resolution"] = float(values["resolution"])
        origin = [float(v) for v in values["origin"].strip("[]").split(",")]
        if "occupied_thresh" in values:
            meta["occupied_thresh"] = float(values["occupied_thresh"])
        if "free_thresh" in values:
            meta["free_thresh"] = float(values["free_thresh"])
        if "negate" in values:
            meta["negate"] = int(values["negate"]) != 0
    except ValueError as error:
        raise ValueError(f"{name}: not a number ({error})") from None
    if len(origin) != 3:
        raise ValueError(f"{name}: origin must be [x, y, yaw]")
    meta["origin"] = origin
    meta["mode"] = values.get("mode", "trinary")
    if meta["mode"] not in ("trinary", "scale", "raw"):
        raise ValueError(f"{name}: mode must be trinary, scale or raw")
    if not meta["resolution"] > 0:
        raise ValueError(f"{name}: resolution must be > 0")
    if not 0 <= meta["free_thresh"] < meta["occupied_thresh"] <= 1:
        raise ValueError(f"{name}: thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1")
    return meta


def _classify(average, transparent, meta):
    if meta["negate"]:
        average = 255.0 - average
    if meta["mode"] == "raw":
        value = int(average)
        return -1 if value > 100 else value
    occ = (255.0 - average) / 255.0
    if occ > meta["occupied_thresh"]:
        return 100
    if occ < meta["free_thresh"]:
        return 0
    if meta["mode"] == "trinary" or transparent:
        return -1
    return int(99.0 * (occ - meta["free_thresh"]) / (meta["occupied_thresh"] - meta["free_thresh"]))


def _scaled(total, count, maxval):
    if maxval == 255:
        return total / count
    return (total / count) * 255.0 / maxval


def _read_pgm(data, name):
    if data[:2] not in (b"P5", b"P2"):
        raise ValueError(f"{name}: wrong magic number: not a PGM (P5/P2) or PNG image")
    tokens, position = [], 2
    while len(tokens) < 3:
        while position < len(data) and (data[position:position + 1].isspace() or data[position:position + 1] == b"#"):
            if data[position:position + 1] == b"#":
                end = data.find(b"\n", position)
                position = len(data) if end < 0 else end + 1
            else:
                position += 1
        start = position
        while position < len(data) and data[position:position + 1].isdigit():
            position += 1
        if start == position:
            raise ValueError(f"{name}: truncated or malformed PGM header")
        tokens.append(int(data[start:position]))
    width, height, maxval = tokens
    if width < 1 or height < 1 or not 1 <= maxval <= 65535:
        raise ValueError(f"{name}: bad PGM size or maxval")
    if data[:2] == b"P5":
        raster = data[position + 1:]
        if maxval < 256:
            if len(raster) < width * height:
                raise ValueError(f"{name}: truncated PGM raster")
            samples = raster[:width * height]
        else:
            if len(raster) < 2 * width * height:
                raise ValueError(f"{name}: truncated PGM raster")
            samples = list(struct.unpack(f">{width * height}H", raster[:2 * width * height]))
    else:
        samples = [int(token) for token in data[position:].split()]
        if len(samples) < width * height:
            raise ValueError(f"{name}: truncated PGM raster")
        samples = samples[:width * height]
    if any(sample > maxval for sample in (samples if maxval not in (255, 65535) else ())):
        raise ValueError(f"{name}: a sample exceeds maxval {maxval}")
    return width, height, 1, maxval, samples


def _read_png(data, name):
    try:
        import png  # Debian python3-png
    except ImportError:
        png = None
    if png is not None:
        try:
            width, height, rows, info = png.Reader(bytes=data).asDirect()
        except Exception as error:
            raise ValueError(f"{name}: malformed PNG ({error})") from None
        channels = info["planes"]
        maxval = (1 << info["bitdepth"]) - 1
        samples = [sample for row in rows for sample in row]
        return width, height, channels, maxval, samples
    try:
        import io
        from PIL import Image  # Debian python3-pil
    except ImportError:
        raise ValueError(f"{name}: reading PNG needs python3-png or python3-pil") from None
    image = Image.open(io.BytesIO(data))
    mode = {"1": "L", "P": "RGBA" if "transparency" in image.info else "RGB"}.get(image.mode, image.mode)
    image = image.convert(mode)
    channels = {"L": 1, "LA": 2, "RGB": 3, "RGBA": 4}.get(image.mode)
    if channels is None:
        image, channels = image.convert("RGBA"), 4
    samples = [value for pixel in image.getdata() for value in (pixel if channels > 1 else (pixel,))]
    return image.width, image.height, channels, 255, samples


def image_to_grid(data, meta, name="image"):
    """Decodes PGM or PNG bytes into an OccupancyGrid with `meta`'s rules."""
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        width, height, channels, maxval, samples = _read_png(data, name)
    else:
        width, height, channels, maxval, samples = _read_pgm(data, name)
    if channels == 1:
        table = bytes((_classify(_scaled(s, 1, maxval), False, meta)) & 0xff for s in range(maxval + 1))
        if isinstance(samples, (bytes, bytearray)):
            cells = bytes(samples).translate(table)
        else:
            cells = bytes(table[s] for s in samples)
    else:
        has_alpha = channels in (2, 4)
        trinary = meta["mode"] == "trinary"
        out = bytearray(width * height)
        for i in range(width * height):
            pixel = samples[i * channels:(i + 1) * channels]
            alpha = maxval
            if channels == 2:
                alpha, total, count = pixel[1], 3 * pixel[0], 3
            else:
                total, count = pixel[0] + pixel[1] + pixel[2], 3
                if channels == 4:
                    alpha = pixel[3]
            if has_alpha and trinary:
                total, count = total + alpha, count + 1
            out[i] = _classify(_scaled(total, count, maxval), has_alpha and alpha == 0, meta) & 0xff
        cells = bytes(out)
    rows = [cells[row * width:(row + 1) * width] for row in range(height)]
    grid = grid_pb2.OccupancyGrid(width=width, height=height, resolution_m=meta["resolution"],
                                  data=b"".join(reversed(rows)))
    grid.origin.x, grid.origin.y, grid.origin.yaw = meta["origin"]
    return grid


def _read_movingai(text, name, resolution):
    lines = text.replace("\r\n", "\n").split("\n")
    header = {}
    index = 0
    while index < len(lines) and lines[index].strip() != "map":
        parts = lines[index].split()
        if len(parts) == 2:
            header[parts[0]] = parts[1]
        index += 1
    try:
        width, height = int(header["width"]), int(header["height"])
    except (KeyError, ValueError):
        raise ValueError(f"{name}: MovingAI header needs 'height H', 'width W' and 'map'") from None
    rows = lines[index + 1:index + 1 + height]
    if len(rows) != height or any(len(row) < width for row in rows):
        raise ValueError(f"{name}: expected {height} rows of {width} characters")
    table = {".": 0, "G": 0, "S": 0, "@": 100, "O": 100, "T": 100, "W": 100}
    cells = bytearray()
    for row in reversed(rows):
        for char in row[:width]:
            if char not in table:
                raise ValueError(f"{name}: unknown map character {char!r}")
            cells.append(table[char])
    return grid_pb2.OccupancyGrid(width=width, height=height, resolution_m=resolution, data=bytes(cells))


def load_map(path, resolution=None, origin=(0.0, 0.0, 0.0)):
    """An OccupancyGrid from a ROS YAML, a PGM/PNG (with `resolution`, metres per cell) or a MovingAI .map."""
    name = os.fspath(path)
    try:
        with open(name, "rb") as f:
            data = f.read()
    except OSError as error:
        raise ValueError(f"{name}: cannot read ({error.strerror})") from None
    if name.endswith((".yaml", ".yml")):
        meta = parse_ros_yaml(data.decode("utf-8", "replace"), name)
        image = meta["image"]
        if not os.path.isabs(image):
            image = os.path.join(os.path.dirname(name), image)
        try:
            with open(image, "rb") as f:
                image_data = f.read()
        except OSError as error:
            raise ValueError(f"{image}: cannot read ({error.strerror})") from None
        return image_to_grid(image_data, meta, image)
    if name.endswith(".map"):
        return _read_movingai(data.decode("ascii", "replace"), name, resolution or DEFAULT_MOVINGAI_RESOLUTION)
    if resolution is None or not resolution > 0:
        raise ValueError(f"{name}: a bare image needs resolution > 0 (metres per cell)")
    meta = {"negate": False, "occupied_thresh": DEFAULT_OCCUPIED_THRESH, "free_thresh": DEFAULT_FREE_THRESH,
            "mode": "trinary", "resolution": float(resolution), "origin": list(origin)}
    return image_to_grid(data, meta, name)
