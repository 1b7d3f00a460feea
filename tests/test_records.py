"""playful.records: classes that behave as the dataclasses they replace, made at less cost."""

from __future__ import annotations

import copy
import dataclasses
import pickle
from typing import ClassVar

import pytest

from playful import records
from playful.records import FrozenInstanceError, field, record


def _pair(name: str, decorate, make_field):
    """The same class twice over: as a dataclass and as a record."""

    @decorate(frozen=True, slots=True)
    class Frozen:
        """A frozen, slotted class with defaults and a property."""

        number: int
        text: "str" = "a"
        items: tuple = make_field(default_factory=tuple)

        @property
        def next(self) -> int:
            return self.number + 1

    @decorate
    class Mutable:
        first: int
        hidden: list = make_field(default_factory=list, repr=False)
        last: int = 3

        def __post_init__(self) -> None:
            self.last += 1

    for cls in (Frozen, Mutable):
        cls.__qualname__ = f"{cls.__name__}{name}"
        globals()[cls.__qualname__] = cls  # picklable by name
    return Frozen, Mutable


DC_FROZEN, DC_MUTABLE = _pair("DC", dataclasses.dataclass, dataclasses.field)
REC_FROZEN, REC_MUTABLE = _pair("Rec", record, field)


def _shown(text: str) -> str:
    return text.replace("DC", "X").replace("Rec", "X")


@pytest.mark.parametrize("make", [
    lambda F, M: F(1), lambda F, M: F(2, "b", (1,)), lambda F, M: F(number=3, items=("x",)),
    lambda F, M: M(1), lambda F, M: M(1, [2], 5), lambda F, M: M(first=0, last=0),
])
def test_a_record_behaves_as_its_dataclass(make):
    dc, rec = make(DC_FROZEN, DC_MUTABLE), make(REC_FROZEN, REC_MUTABLE)
    assert _shown(repr(rec)) == _shown(repr(dc))
    assert (rec == make(REC_FROZEN, REC_MUTABLE)) == (dc == make(DC_FROZEN, DC_MUTABLE))
    assert (rec == object()) is False and rec != dc
    hashable = type(dc).__hash__ is not None
    assert (type(rec).__hash__ is not None) == hashable
    if hashable:
        assert hash(rec) == hash(dc)  # the same tuple's: sets and dicts order them alike
    assert type(rec).__match_args__ == type(dc).__match_args__
    assert [f.name for f in records.fields(rec)] == [f.name for f in dataclasses.fields(dc)]


def test_frozen_records_refuse_changes_and_still_copy_and_pickle():
    rec = REC_FROZEN(1, "b", (2,))
    for change in (lambda: setattr(rec, "number", 2), lambda: delattr(rec, "text"),
                   lambda: setattr(rec, "other", 1)):
        with pytest.raises(FrozenInstanceError):
            change()
    assert isinstance(FrozenInstanceError(), AttributeError)
    assert REC_FROZEN.__slots__ == ("number", "text", "items") and not hasattr(rec, "__dict__")
    assert rec.next == 2
    for again in (pickle.loads(pickle.dumps(rec)), copy.copy(rec), copy.deepcopy(rec)):
        assert again == rec and again is not rec


def test_defaults_factories_and_post_init():
    a, b = REC_MUTABLE(1), REC_MUTABLE(1)
    assert a.hidden == [] and a.hidden is not b.hidden and a.last == 4
    assert REC_MUTABLE.last == 3 and not hasattr(REC_MUTABLE, "hidden")  # as dataclasses leave them
    a.first = 7  # a mutable record is mutable
    assert a.first == 7 and a != b


def test_replace_makes_a_new_record():
    rec = REC_FROZEN(1, "b")
    assert records.replace(rec, text="c") == REC_FROZEN(1, "c") and rec.text == "b"
    with pytest.raises(TypeError):
        records.replace(rec, nothing=1)
    with pytest.raises(TypeError):
        records.fields(object())


def test_methods_a_class_defines_are_kept():
    @record(frozen=True)
    class Loose:
        value: float

        def __eq__(self, other):
            return isinstance(other, Loose) and abs(self.value - other.value) < 0.5

        def __hash__(self):
            return 0

    assert Loose(1.0) == Loose(1.2) and hash(Loose(3.0)) == 0


def test_wrong_definitions_and_calls_are_refused():
    with pytest.raises(TypeError, match="non-default argument 'b' follows default argument"):
        @record
        class Bad:
            a: int = 1
            b: int
    with pytest.raises(ValueError):
        field(default=1, default_factory=list)
    with pytest.raises(TypeError):
        REC_FROZEN()
    with pytest.raises(TypeError):
        REC_FROZEN(1, "a", (), 4)


def test_class_variables_are_not_fields():
    @record
    class WithClassVar:
        LIMIT: ClassVar[int] = 3
        value: int = 0

    assert [f.name for f in records.fields(WithClassVar)] == ["value"] and WithClassVar.LIMIT == 3


def test_a_recursive_repr_ends():
    @record
    class Node:
        children: list

    node = Node([])
    node.children.append(node)
    assert repr(node) == "test_a_recursive_repr_ends.<locals>.Node(children=[...])"
