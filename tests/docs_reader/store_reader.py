"""A voxstore store reader written from docs/store_format.md alone (no engine code).

Reads catalog.json, a step's index blob (the compact interval tree) and its brick file, answers
"which metacells are active for isovalue λ" by walking the tree as the document describes, and
decodes the active metacells' records; reads the step's metacell map (BONO tree, bitmap,
locations, sub-block ranges). Checksums are verified when python3-xxhash is installed;
zstd chunks need python3-zstandard.
"""
import json
import os
import struct

import numpy as np

try:
    import xxhash
except ImportError:  # checksums are then not verified
    xxhash = None
try:
    import zstandard
except ImportError:  # stores compressed with zstd are then refused
    zstandard = None

# Sample types by catalog name: numpy dtype, on-disk code, struct format character.
TYPES = {"uint8": ("<u1", 1, "B"), "uint16": ("<u2", 2, "H"), "int16": ("<i2", 3, "h"), "float32": ("<f4", 4, "f")}
TYPE_OF_CODE = {code: np.dtype(dt) for dt, code, _ in TYPES.values()}
STRUCT_OF_TYPE = {np.dtype(dt): c for dt, _, c in TYPES.values()}


class FormatError(Exception):
    pass


def _check(data, expected, what):
    if xxhash is not None and xxhash.xxh3_64_intdigest(data) != expected:
        raise FormatError(what + ": checksum mismatch")


class Catalog:
    def __init__(self, store_dir):
        path = os.path.join(store_dir, "catalog.json")
        with open(path) as f:
            j = json.load(f)
        if j["format"] != "voxstore" or j["format_version"] != 1:
            raise FormatError(path + ": not a version 1 voxstore catalog")
        if j["partitions"] != 1:
            raise FormatError(path + ": a partitioned store; open one partition")
        self.store_dir = store_dir
        self.dims = tuple(j["dims"])
        self.dtype = np.dtype(TYPES[j["type"]][0])
        self.m = j["metacell_size"]
        self.steps = {e["timestep"]: e for e in j["timesteps"]}
        # Metacells per axis: ceil((n - 1) / m).
        self.grid = tuple(-(-(n - 1) // self.m) for n in self.dims)

    def step_dir(self, t):
        return os.path.join(self.store_dir, self.steps[t]["directory"])

    def record_bytes(self):
        return 4 + (2 + (self.m + 1) ** 3) * self.dtype.itemsize


def read_blob(path, kind):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, zero, blob_kind, length, checksum, header_checksum = struct.unpack_from("<8sII8sQQQ", data)
    if magic != b"VOXSBLOB" or version != 1 or zero != 0:
        raise FormatError(path + ": not a blob file")
    _check(data[:40], header_checksum, path + " header")
    if blob_kind.rstrip(b"\0") != kind:
        raise FormatError(path + ": holds a %r blob" % blob_kind)
    if len(data) != 48 + length:
        raise FormatError(path + ": truncated")
    payload = data[48:]
    _check(payload, checksum, path)
    return payload


def read_histogram(catalog, t):
    """The step's value histogram ("Histogram file"): (min, max, bin_lo, bin_width, counts)."""
    payload = read_blob(os.path.join(catalog.step_dir(t), "histogram"), b"hist")
    lo, hi, bin_lo, bin_width, n = struct.unpack_from("<ddddI", payload)
    if len(payload) != 36 + 8 * n:
        raise FormatError("histogram: %d bytes for %d bins" % (len(payload), n))
    return lo, hi, bin_lo, bin_width, np.frombuffer(payload, dtype="<u8", offset=36)


def read_gradient_ranges(catalog, t):
    """Every metacell's (min, max) gradient magnitude by id ("Gradient ranges file"), float32."""
    payload = read_blob(os.path.join(catalog.step_dir(t), "gradient_ranges"), b"gradrng")
    if zstandard is None:
        return None
    raw = zstandard.ZstdDecompressor().decompress(payload, max_output_size=8 * int(np.prod(catalog.grid)))
    return np.frombuffer(raw, dtype="<f4").reshape(-1, 2)


class Brick:
    """One index entry: a run of `count` records from `position`, all with this vmax."""

    def __init__(self, vmax, smallest_vmin, position, count):
        self.vmax, self.smallest_vmin, self.position, self.count = vmax, smallest_vmin, position, count


class Node:
    def __init__(self, split, bricks):
        self.split, self.bricks, self.left, self.right = split, bricks, None, None


class IntervalTree:
    def __init__(self, payload, dtype):
        body, (checksum,) = payload[:-8], struct.unpack_from("<Q", payload, len(payload) - 8)
        _check(body, checksum, "index")
        magic, version, type_code, zero, nodes, entries, self.n_intervals, self.n_endpoints = struct.unpack_from(
            "<4sBBHIIQQ", body)
        if magic != b"VCIT" or version not in (1, 2) or zero != 0 or TYPE_OF_CODE[type_code] != dtype:
            raise FormatError("index: bad header")
        self._body, self._t, self._pos = body, STRUCT_OF_TYPE[dtype], 32
        self.records_per_chunk = self._take("<I")[0] if version == 2 else 0
        self._records = 0
        self.bricks = []
        self.node_count = 0
        self.root = self._parse_node() if nodes else None
        if self.node_count != nodes or len(self.bricks) != entries:
            raise FormatError("index: node or brick count differs from the header")
        self.record_count = self._records
        # The chunk summary is not needed to find active records; skip over it and check the size.
        summary = sum(self._boundaries(b) for b in self.bricks)
        if self._pos + summary * dtype.itemsize != len(body):
            raise FormatError("index: size does not match nodes, bricks and chunk summary")

    def _take(self, fmt):
        values = struct.unpack_from(fmt, self._body, self._pos)
        self._pos += struct.calcsize(fmt)
        return values

    def _parse_node(self):
        # Pre-order: the node, its whole left subtree, then its right subtree.
        self.node_count += 1
        split, children, brick_count = self._take("<" + self._t + "BI")
        bricks = []
        for _ in range(brick_count):
            vmax, smallest_vmin, count = self._take("<" + 2 * self._t + "I")
            bricks.append(Brick(vmax, smallest_vmin, self._records, count))
            self._records += count
        self.bricks.extend(bricks)
        node = Node(split, bricks)
        if children & 1:
            node.left = self._parse_node()
        if children & 2:
            node.right = self._parse_node()
        return node

    def _boundaries(self, brick):
        r = self.records_per_chunk
        if r == 0:
            return 0
        return (brick.position + brick.count - 1) // r - brick.position // r

    def ranges(self, iso):
        """(first record, count, prefix_only) runs holding the active metacells, in file order.
        prefix_only: only the leading records with vmin < iso are active."""
        out, node = [], self.root
        while node is not None:
            if iso > node.split:
                whole = [b for b in node.bricks if b.vmax >= iso]
                if whole:
                    out.append((whole[0].position, sum(b.count for b in whole), False))
                node = node.right
            else:
                out += [(b.position, b.count, True) for b in node.bricks if b.smallest_vmin < iso]
                node = node.left if iso < node.split else None
        return out


class BrickFile:
    def __init__(self, path, record_bytes):
        self.path = path
        with open(path, "rb") as f:
            self.data = f.read()
        d = self.data
        if d[:8] != b"VOXBRICK" or d[-8:] != b"VOXBRICK":
            raise FormatError(path + ": bad magic")
        magic, version, self.record_bytes, self.records_per_chunk, self.compression = struct.unpack_from("<8sIIIB", d)
        _check(d[:56], struct.unpack_from("<Q", d, 56)[0], path + " header")
        footer = d[-72:]
        (_, f_record_bytes, self.record_count, f_per_chunk, f_compression, table_offset, table_bytes, table_checksum,
         file_size, footer_checksum) = struct.unpack_from("<IIQIB3xQQQQQ", footer)
        _check(footer[:56], footer_checksum, path + " footer")
        if (version != 1 or file_size != len(d) or self.record_bytes != record_bytes or
                (f_record_bytes, f_per_chunk, f_compression) !=
                (self.record_bytes, self.records_per_chunk, self.compression)):
            raise FormatError(path + ": header and footer disagree with each other or the catalog")
        if self.compression == 1 and zstandard is None:
            raise FormatError(path + ": zstd chunks and no python3-zstandard")
        table = d[table_offset:table_offset + table_bytes]
        _check(table, table_checksum, path + " chunk table")
        self.chunks = [struct.unpack_from("<QIIQ", table, 24 * i) for i in range(table_bytes // 24)]
        if len(self.chunks) != -(-self.record_count // self.records_per_chunk):
            raise FormatError(path + ": chunk count")
        self._cache = {}

    def _chunk(self, c):
        if c not in self._cache:
            offset, stored, raw, checksum = self.chunks[c]
            if self.compression == 0 and offset % 4096 != 0:
                raise FormatError(self.path + ": chunk %d not 4 KiB-aligned" % c)
            stored_bytes = self.data[offset:offset + stored]
            _check(stored_bytes, checksum, self.path + " chunk %d" % c)
            if self.compression == 1:
                stored_bytes = zstandard.ZstdDecompressor().decompress(stored_bytes, max_output_size=raw)
            if len(stored_bytes) != raw:
                raise FormatError(self.path + ": chunk %d holds %d bytes, not %d" % (c, len(stored_bytes), raw))
            self._cache = {c: stored_bytes}  # records are read in increasing order: keep one chunk
        return self._cache[c]

    def record(self, r):
        chunk = self._chunk(r // self.records_per_chunk)
        at = (r % self.records_per_chunk) * self.record_bytes
        return chunk[at:at + self.record_bytes]


class Step:
    def __init__(self, catalog, t):
        self.catalog = catalog
        d = catalog.step_dir(t)
        payload = read_blob(os.path.join(d, "index"), b"cit")
        self.index_payload_bytes = len(payload)
        self.tree = IntervalTree(payload, catalog.dtype)
        self.bricks = BrickFile(os.path.join(d, "bricks"), catalog.record_bytes())
        if self.bricks.record_count != self.tree.record_count:
            raise FormatError(d + ": index and bricks hold different record counts")

    def decode(self, raw):
        """(id, vmin, vmax, samples[z, y, x] of (m + 1)^3 vertices) of one metacell record."""
        side = self.catalog.m + 1
        values = np.frombuffer(raw, dtype=self.catalog.dtype, offset=4)
        return struct.unpack_from("<I", raw)[0], float(values[0]), float(values[1]), values[2:].reshape(side, side, side)

    def active(self, iso):
        """The active metacells (vmin < iso <= vmax) as {id: samples}."""
        out = {}
        for first, count, prefix_only in self.tree.ranges(iso):
            for r in range(first, first + count):
                mid, vmin, vmax, samples = self.decode(self.bricks.record(r))
                if prefix_only and not vmin < iso:
                    break
                if not vmin < iso <= vmax:
                    raise FormatError("record %d (metacell %d) listed by the index but not active" % (r, mid))
                out[mid] = samples
        return out


class MetacellMap:
    """A step's `metacells` file: per metacell its BONO leaf range, whether the brick file holds it
    and where, and its sub-block ranges; plus the BONO tree's inner nodes."""

    def __init__(self, catalog, t):
        path = os.path.join(catalog.step_dir(t), "metacells")
        with open(path, "rb") as f:
            data = f.read()
        (magic, version, m, type_code, compression, self.count, bono_bytes, held, payload_bytes,
         header_checksum) = struct.unpack_from("<8sIIIIQQQQQ", data)
        if magic != b"VXMCMAP1" or version != 1 or data[-8:] != b"VXMCMEND":
            raise FormatError(path + ": bad magic or version")
        _check(data[:56], header_checksum, path + " header")
        grid = catalog.grid
        if (m, TYPE_OF_CODE[type_code], self.count) != (catalog.m, catalog.dtype, grid[0] * grid[1] * grid[2]):
            raise FormatError(path + ": another grid or type than the catalog's")
        stored = data[64:-16]
        _check(stored, struct.unpack_from("<Q", data, len(data) - 16)[0], path)
        payload = zstandard.ZstdDecompressor().decompress(stored, max_output_size=payload_bytes) if compression else stored
        dtype, t = catalog.dtype, catalog.dtype.itemsize
        self.sizes = [b for b in (4, 8) if b < m]
        s = sum((m // b) ** 3 for b in self.sizes) * 2 * t
        words = -(-self.count // 64)
        if len(payload) != payload_bytes or payload_bytes != bono_bytes + 8 * words + (4 + s) * held:
            raise FormatError(path + ": payload size")
        self.m = m
        self._parse_bono(payload[:bono_bytes], grid, dtype, path)
        bits = np.frombuffer(payload, "<u8", words, bono_bytes)
        self.held = [i for i in range(self.count) if (int(bits[i // 64]) >> (i % 64)) & 1]
        if len(self.held) != held:
            raise FormatError(path + ": bitmap and header disagree")
        at = bono_bytes + 8 * words
        self.location = dict(zip(self.held, np.frombuffer(payload, "<u4", held, at).tolist()))
        ranges = np.frombuffer(payload, dtype, held * s // t, at + 4 * held).reshape(held, -1, 2)
        self.sub_blocks = dict(zip(self.held, ranges))

    def _parse_bono(self, bono, grid, dtype, path):
        magic, gx, gy, gz, nodes, level, type_code = struct.unpack_from("<8sqqqQII", bono)
        if magic != b"VXBONO02" or (gx, gy, gz) != grid or TYPE_OF_CODE[type_code] != dtype:
            raise FormatError(path + ": BONO tree header")
        _check(bono[:-8], struct.unpack_from("<Q", bono, len(bono) - 8)[0], path + " BONO tree")
        ranges = np.frombuffer(bono, dtype, 2 * nodes, 48).reshape(nodes, 2)
        # Node order from the counts alone: a node's children form one group, then each child's
        # subtree follows in octant order.
        order = [((0, 0, 0), level)]
        self.children = {}

        def visit(index):
            origin, l = order[index]
            if l == 0:
                return
            half = 1 << (l - 1)
            first = len(order)
            for c in range(8):
                o = tuple(origin[k] + ((c >> k) & 1) * half for k in range(3))
                if all(o[k] < grid[k] for k in range(3)):
                    order.append((o, l - 1))
            self.children[index] = list(range(first, len(order)))
            for child in self.children[index]:
                visit(child)

        visit(0)
        if len(order) != nodes:
            raise FormatError(path + ": BONO tree of %d nodes, its counts give %d" % (nodes, len(order)))
        self.node_ranges = [tuple(float(v) for v in r) for r in ranges]
        self.leaf = {o[0] + gx * (o[1] + gy * o[2]): self.node_ranges[i] for i, (o, l) in enumerate(order) if l == 0}
