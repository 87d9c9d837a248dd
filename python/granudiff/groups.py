"""HDF5 groups of a granudiff file as Python values: attributes decoded, datasets as numpy arrays.

Strings come back as `str` (the files store fixed-length byte strings, which h5py returns as
bytes), 0-d numbers as Python numbers, everything else as numpy arrays.
"""
import h5py
import numpy as np


def decode(value):
    """An attribute or dataset value as Python: bytes -> str, 0-d -> Python scalar, arrays of
    byte strings -> arrays of str, other arrays unchanged."""
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "S":
            return np.char.decode(value, "utf-8")
        if value.dtype.kind == "O":
            return np.array([decode(v) for v in value.flat], dtype=object).reshape(value.shape)
        return value.item() if value.ndim == 0 else value
    if isinstance(value, np.generic):
        return value.item()
    return value


def attributes(obj):
    """The attributes of an h5py group or dataset as a dict name -> decoded value."""
    return {name: decode(obj.attrs[name]) for name in obj.attrs}


def dataset_value(ds):
    """The whole dataset, decoded (strings as str)."""
    if h5py.check_string_dtype(ds.dtype) is not None:
        return decode(np.asarray(ds.asstr()[()]))
    return decode(ds[()])


class Group(dict):
    """One HDF5 group: a dict name -> numpy array of its datasets (subgroups as Group), its
    attributes in `.attrs`. `group.name` is a shortcut looking in the datasets and subgroups,
    then the attributes (`pdf.lag_time`, `displacement.units`); `group["name"]` always works."""

    def __init__(self, path, items=(), attrs=None):
        super().__init__(items)
        self.path = path
        self.attrs = dict(attrs or {})

    def __getattr__(self, key):
        if key.startswith("__"):
            raise AttributeError(key)
        if key in self:
            return self[key]
        attrs = self.__dict__.get("attrs", {})
        if key in attrs:
            return attrs[key]
        raise AttributeError(
            "%s has no dataset, subgroup or attribute %r (datasets: %s; attributes: %s)"
            % (self.__dict__.get("path", "group"), key, ", ".join(self) or "none",
               ", ".join(attrs) or "none"))

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self) | set(self.attrs))

    def __repr__(self):
        return "<%s %s: %s>" % (type(self).__name__, self.path, ", ".join(self))


def read_group(g, cls=Group):
    """Reads an h5py group whole into `cls` (a Group class), subgroups into the same class."""
    items = {}
    for name, obj in g.items():
        items[name] = read_group(obj, cls) if isinstance(obj, h5py.Group) else dataset_value(obj)
    return cls(g.name, items, attributes(g))
