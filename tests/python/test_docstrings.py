"""Every function, class, method and property of the module has a docstring that help() shows."""
import inspect


def documented(obj):
    """Whether `obj` has words beyond pybind11's generated signature line."""
    doc = inspect.getdoc(obj) or ""
    lines = [l for l in doc.splitlines() if l.strip()]
    name = getattr(obj, "__name__", "")
    words = [l for l in lines if not (name and l.startswith(name + "("))]
    return bool(words)


def test_every_public_name_has_a_docstring(equibal):
    missing = []
    assert documented(equibal)
    for name, obj in vars(equibal).items():
        if name.startswith("__"):
            continue
        if not documented(obj):
            missing.append(name)
        if inspect.isclass(obj):
            for member, value in vars(obj).items():
                if member.startswith("__") or member == "_pybind11_conduit_v1_":
                    continue
                target = value.fget if isinstance(value, property) else value
                if not documented(target):
                    missing.append(f"{name}.{member}")
    assert not missing, missing
