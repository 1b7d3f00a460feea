"""A vocabulary for the paper's abstract examples (a1, e1, f1, ...) and the original forms."""

from playful import Key, Leaf, SchemeType, evaluation


class a(Leaf):
    key: object = None  # untyped: any value


class a1(Leaf):
    out: SchemeType = "s"


class a2(Leaf):
    target: Key | None = None


class a1a(Leaf):
    pass


class a1b(Leaf):
    pass


class greet(Leaf):
    a: str = ""
    b: int = 0


class wave(Leaf):
    resources = ("arm",)


class rest(Leaf):
    resources = ("arm",)


@evaluation
def e() -> bool:
    return True


@evaluation(aliases=("e1a", "e1b", "is_happy"))
def e1() -> bool:
    return True


@evaluation
def e2(target: Key | None = None) -> bool:
    return True


@evaluation(aliases=("f1a", "f1b"))
def f1() -> float:
    return 1.0


@evaluation
def f2(target: Key | None = None) -> float:
    return 2.0
