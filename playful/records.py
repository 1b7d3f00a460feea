"""Records: dataclass-like classes that cost little to define.

A ``playc check`` of a small script defines some fifty classes of records (the syntax
tree's nodes, diagnostics, the checker's tables) before it reads a line, and
:func:`dataclasses.dataclass` spends most of a cold check's import time on them: it
compiles each method apart and inspects the class, and importing :mod:`dataclasses`
imports :mod:`inspect`. :func:`record` makes the same class, compiling little:

* ``__init__`` with the fields in order (defaults, ``field(default_factory=...)``),
  calling ``__post_init__`` when the class has one;
* ``__repr__`` as dataclasses writes it (fields with ``repr=False`` left out);
* ``__eq__`` comparing the fields as a tuple with an object of the same class, and
  ``__hash__`` of that tuple when ``frozen`` (a mutable record is unhashable, as a
  mutable dataclass is); methods the class defines itself are kept;
* ``frozen``: assigning or deleting a field raises :class:`FrozenInstanceError` (an
  ``AttributeError``); ``slots``: the fields are ``__slots__`` (and such a frozen record
  still pickles and copies);
* ``__match_args__``, and :func:`fields` and :func:`replace` for what
  :func:`dataclasses.fields` and :func:`dataclasses.replace` did.

:func:`named_tuple` does the same for a ``typing.NamedTuple`` class.

Only what the toolchain uses is supported: no inheritance between records, no
ordering, no ``kw_only`` and no ``InitVar``; an annotation naming ``ClassVar`` is not a field.
"""

from __future__ import annotations

from operator import attrgetter
from types import CodeType, FunctionType

__all__ = ["FrozenInstanceError", "field", "fields", "named_tuple", "record", "replace"]


class FrozenInstanceError(AttributeError):
    """A field of a frozen record was assigned or deleted."""


class _Missing:
    __slots__ = ()

    def __repr__(self) -> str:
        return "MISSING"


MISSING = _Missing()


class Field:
    """One field of a record: its name, its default or default factory, and whether it is
    shown by ``repr`` and compared by ``==``."""

    __slots__ = ("name", "default", "default_factory", "repr", "compare")

    def __init__(self, default=MISSING, default_factory=MISSING, repr=True, compare=True):  # noqa: A002
        self.name = ""
        self.default = default
        self.default_factory = default_factory
        self.repr = repr
        self.compare = compare

    def __repr__(self) -> str:
        return f"Field(name={self.name!r})"


def field(*, default=MISSING, default_factory=MISSING, repr: bool = True,  # noqa: A002
          compare: bool = True):
    """A field's options, as :func:`dataclasses.field` takes them."""
    if default is not MISSING and default_factory is not MISSING:
        raise ValueError("cannot specify both default and default_factory")
    return Field(default, default_factory, repr, compare)


def fields(obj) -> tuple[Field, ...]:
    """The fields of a record class or instance, in order."""
    try:
        return obj.__record_fields__
    except AttributeError:
        raise TypeError("must be called with a record type or instance") from None


def replace(obj, /, **changes):
    """A new record of ``obj``'s class with ``changes`` made to its fields."""
    for f in fields(obj):
        if f.name not in changes:
            changes[f.name] = getattr(obj, f.name)
    return obj.__class__(**changes)


def record(cls=None, /, *, frozen: bool = False, slots: bool = False):
    """Make ``cls`` a record (see the module's docstring); ``@record`` or ``@record(...)``."""
    if cls is None:
        return lambda c: _make(c, frozen, slots)
    return _make(cls, frozen, slots)


def _fields_of(cls) -> list[Field]:
    found = []
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if "ClassVar" in str(annotation):
            continue
        value = cls.__dict__.get(name, MISSING)
        f = value if isinstance(value, Field) else Field(default=value)
        f.name = name
        found.append(f)
    return found


def _make(cls, frozen: bool, slots: bool):
    own = _fields_of(cls)
    names = tuple(f.name for f in own)
    if slots:
        cls = _with_slots(cls, names)
    methods = {"__init__": _init(cls, own, frozen), "__repr__": _repr, "__eq__": _eq}
    if frozen:
        methods["__setattr__"], methods["__delattr__"] = _frozen_setattr, _frozen_delattr
        if slots:
            methods["__getstate__"], methods["__setstate__"] = _getstate, _setstate
    explicit_hash = cls.__dict__.get("__hash__", MISSING)
    explicit_hash = not (explicit_hash is MISSING or (explicit_hash is None and "__eq__" in cls.__dict__))
    for name, method in methods.items():
        if name not in cls.__dict__:
            setattr(cls, name, method)
        elif frozen and name in ("__setattr__", "__delattr__"):
            raise TypeError(f"cannot overwrite attribute {name} in class {cls.__name__}")
    if not explicit_hash:
        cls.__hash__ = _hash if frozen else None
    for f in own:  # a default stays readable on the class, as with dataclasses (not a Field)
        if not slots and isinstance(cls.__dict__.get(f.name), Field):
            if f.default is MISSING:
                delattr(cls, f.name)
            else:
                setattr(cls, f.name, f.default)
    compared = [f.name for f in own if f.compare]
    cls.__record_fields__ = tuple(own)
    cls.__record_names__ = frozenset(names)
    cls.__record_key__ = (attrgetter(*compared) if len(compared) > 1 else
                          (lambda self, name=compared[0]: (getattr(self, name),)) if compared else
                          (lambda self: ()))
    cls.__match_args__ = names
    return cls


def _init(cls, own: list[Field], frozen: bool):
    """The record's ``__init__``, its parameters the fields: a function of one compiled
    template per shape (how many fields, which have a default factory, frozen or not, with
    or without ``__post_init__``), its placeholder names replaced by the fields' (the
    compiler costs more than the rest of a record's making)."""
    defaults, factories, defaulted = [], {}, False
    for i, f in enumerate(own):
        if f.default_factory is not MISSING:
            factories[f"__record_factory{i}__"] = f.default_factory
            defaults.append(MISSING)
        elif f.default is not MISSING:
            defaults.append(f.default)
        elif defaulted:
            raise TypeError(f"non-default argument {f.name!r} follows default argument")
        defaulted = defaulted or f.default_factory is not MISSING or f.default is not MISSING
    shape = (len(own), frozen, tuple(f.default_factory is not MISSING for f in own),
             hasattr(cls, "__post_init__"))
    template = _TEMPLATES.get(shape) or _TEMPLATES.setdefault(shape, _template(*shape))
    names = {f"_p{i}_": f.name for i, f in enumerate(own)}
    code = template.replace(co_varnames=tuple(names.get(n, n) for n in template.co_varnames),
                            co_names=tuple(names.get(n, n) for n in template.co_names),
                            co_consts=tuple(names.get(c, c) if type(c) is str else c
                                            for c in template.co_consts),
                            co_qualname=f"{cls.__qualname__}.__init__")
    ns = {"__record_set__": object.__setattr__, "__record_missing__": MISSING, **factories}
    init = FunctionType(code, ns, "__init__", tuple(defaults))
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    return init


_TEMPLATES: dict[tuple, CodeType] = {}


def _template(count: int, frozen: bool, factories: tuple[bool, ...], post_init: bool) -> CodeType:
    """The code of ``__init__`` for one shape, with ``_pN_`` for the Nth field's name."""
    body = []
    for i in range(count):
        value = f"__record_factory{i}__() if _p{i}_ is __record_missing__ else _p{i}_" if factories[i] else f"_p{i}_"
        body.append(f"    __record_set__(self, '_p{i}_', {value})" if frozen else f"    self._p{i}_ = {value}")
    if post_init:
        body.append("    self.__post_init__()")
    params = "".join(f", _p{i}_" for i in range(count))
    source = "\n".join([f"def __init__(self{params}):", *(body or ["    pass"])])
    ns: dict = {}
    exec(source, ns)  # noqa: S102 - the source is made here, from the shape alone
    return ns["__init__"].__code__


def _with_slots(cls, names: tuple[str, ...]):
    """``cls`` made again with its fields as ``__slots__`` (they must be given at creation)."""
    body = dict(cls.__dict__)
    for name in names:
        body.pop(name, None)
    body.pop("__dict__", None)
    body.pop("__weakref__", None)
    body["__slots__"] = tuple(names)
    made = type(cls)(cls.__name__, cls.__bases__, body)
    made.__qualname__ = cls.__qualname__
    return made


_REPRS_UNDER_WAY: set[tuple[int, int]] = set()


def _repr(self) -> str:
    """``Class(field=value, ...)``; ``...`` for a record met again inside its own repr."""
    from _thread import get_ident

    key = (id(self), get_ident())
    if key in _REPRS_UNDER_WAY:
        return "..."
    _REPRS_UNDER_WAY.add(key)
    try:
        inside = ", ".join(f"{f.name}={getattr(self, f.name)!r}" for f in self.__record_fields__ if f.repr)
    finally:
        _REPRS_UNDER_WAY.discard(key)
    return f"{self.__class__.__qualname__}({inside})"


def _eq(self, other):
    if other.__class__ is self.__class__:
        key = self.__record_key__
        return key(self) == key(other)
    return NotImplemented


def _hash(self) -> int:
    return hash(self.__record_key__(self))


def _frozen_setattr(self, name: str, value) -> None:
    if "__record_fields__" in type(self).__dict__ or name in self.__record_names__:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")
    object.__setattr__(self, name, value)


def _frozen_delattr(self, name: str) -> None:
    if "__record_fields__" in type(self).__dict__ or name in self.__record_names__:
        raise FrozenInstanceError(f"cannot delete field {name!r}")
    object.__delattr__(self, name)


def _getstate(self):
    return [getattr(self, f.name) for f in self.__record_fields__]


def _setstate(self, state) -> None:
    for f, value in zip(self.__record_fields__, state):
        object.__setattr__(self, f.name, value)


def named_tuple(cls):
    """``cls`` (fields annotated, defaults given, methods) as a ``typing.NamedTuple`` class
    body makes it, without importing :mod:`typing` (3 ms of a cold check): a subclass of
    :func:`collections.namedtuple` of its fields, with no ``__dict__``."""
    from collections import namedtuple

    names = [n for n, a in cls.__dict__.get("__annotations__", {}).items() if "ClassVar" not in str(a)]
    defaults = [cls.__dict__[n] for n in names if n in cls.__dict__]
    if any(n not in cls.__dict__ for n in names[len(names) - len(defaults):]):
        raise TypeError(f"{cls.__name__}: a field without a default follows one with a default")
    base = namedtuple(cls.__name__, names, defaults=defaults, module=cls.__module__)
    body = {k: v for k, v in cls.__dict__.items() if k not in names and k not in ("__dict__", "__weakref__")}
    made = type(cls.__name__, (base,), {**body, "__slots__": ()})
    made.__qualname__ = cls.__qualname__
    return made
