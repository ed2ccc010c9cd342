"""Base classes that let Python's garbage collector free our systems and the Diagrams holding them.

Under pydrake 1.51 a Python subclass of ``LeafSystem`` or ``Diagram`` is never collected once it
is part of a reference cycle, and every system is: its ports, its DiagramBuilder and the built
Diagram refer to each other.  Two causes, handled here for every subclass:

* the subclass's instance dictionary is visited twice by the collector (once by Python, once by
  pybind11), so the collector counts it as referenced from outside: the metaclass gives every
  subclass an empty ``__slots__``, which keeps pybind11's dictionary as the only one;
* references held in C++, where the collector cannot see them: callbacks (output port
  calculators and allocators; :class:`LeafSystem` keeps each in the system's own dictionary and
  hands C++ a trampoline holding it weakly; a cache entry's ``ValueProducer`` takes
  :func:`weak_method`) and the link from a ``CacheEntry`` handle to its system
  (:meth:`LeafSystem.DeclareCacheEntry` returns a handle that refers to the system weakly).

Import ``LeafSystem`` and ``Diagram`` from here instead of ``pydrake.systems.framework``; the
subclasses read and behave the same (decisions: "Long runs: systems the collector can free").
"""

from __future__ import annotations

import weakref

from pydrake.systems.framework import Diagram as _Diagram
from pydrake.systems.framework import LeafSystem as _LeafSystem

_CALLBACKS = "_drake_dmp_callbacks"


class _Slotted(type(_LeafSystem)):
    """pybind11's metaclass that adds ``__slots__ = ()`` to each class it makes (see the module doc)."""

    def __new__(mcs, name, bases, namespace, **kwargs):
        namespace.setdefault("__slots__", ())
        return super().__new__(mcs, name, bases, namespace, **kwargs)


def weak_method(method):
    """``method`` (bound) as a callable that does not keep its object alive, for callbacks stored in
    C++ (e.g. a ``ValueProducer``'s ``calc``) whose object outlives every call."""
    func, ref = method.__func__, weakref.ref(method.__self__)

    def call(*args):
        return func(ref(), *args)

    return call


def _held(system, fn):
    """``fn`` kept alive by ``system``'s dictionary, and a trampoline that refers to it weakly."""
    system.__dict__.setdefault(_CALLBACKS, []).append(fn)
    ref = weakref.ref(fn)

    def call(*args):
        return ref()(*args)

    return call


class LeafSystem(_LeafSystem, metaclass=_Slotted):
    """pydrake's ``LeafSystem`` whose instances the garbage collector can free (see the module doc)."""

    def DeclareVectorOutputPort(self, name, size, calc, *args, **kwargs):
        """pydrake's ``DeclareVectorOutputPort``, ``calc`` held as :func:`_held` holds it."""
        return super().DeclareVectorOutputPort(name, size, _held(self, calc), *args, **kwargs)

    def DeclareAbstractOutputPort(self, name, alloc, calc, *args, **kwargs):
        """pydrake's ``DeclareAbstractOutputPort``, ``alloc`` and ``calc`` held as :func:`_held` holds them."""
        return super().DeclareAbstractOutputPort(name, _held(self, alloc), _held(self, calc), *args, **kwargs)

    def DeclareCacheEntry(self, *args, **kwargs):
        """pydrake's ``DeclareCacheEntry``; the returned handle has the entry's ``Eval`` and ``ticket``."""
        entry = super().DeclareCacheEntry(*args, **kwargs)
        return _CacheEntry(self, entry.cache_index(), entry.ticket())


class _CacheEntry:
    """A cache entry of a system, by index, that does not keep the system alive."""

    __slots__ = ("_index", "_system", "_ticket")

    def __init__(self, system, index, ticket):
        self._system, self._index, self._ticket = weakref.ref(system), index, ticket

    def ticket(self):
        return self._ticket

    def Eval(self, context):
        return self._system().get_cache_entry(self._index).Eval(context)


class Diagram(_Diagram, metaclass=_Slotted):
    """pydrake's ``Diagram`` whose Python subclasses' instances the garbage collector can free."""
