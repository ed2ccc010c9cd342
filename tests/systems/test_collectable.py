"""Our systems are freed when dropped: a Diagram built, simulated and let go leaves nothing alive.

Under pydrake 1.51 a plain Python ``LeafSystem`` subclass in a reference cycle is never collected
(the first test shows it, so that a pydrake that fixes it tells us to drop the workaround); the
bases of :mod:`drake_dmp.systems.collectable` make every one of ours collectable.
"""

import gc
import importlib
import inspect
import pkgutil
import weakref

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, ValueProducer
from pydrake.systems.framework import LeafSystem as PydrakeLeafSystem
from pydrake.systems.primitives import ConstantVectorSource, VectorLogSink

import drake_dmp
from drake_dmp.systems import collectable
from drake_dmp.systems.collectable import LeafSystem, weak_method


class Doubler(LeafSystem):
    """An input, a cache entry, vector and abstract outputs (bound method and lambda callbacks)."""

    def __init__(self):
        super().__init__()
        self.u = self.DeclareVectorInputPort("u", 1)
        self.cache = self.DeclareCacheEntry("2u", ValueProducer(allocate=lambda: AbstractValue.Make(0.0),
                                                                calc=weak_method(self._double)),
                                            {self.u.ticket()})
        self.DeclareVectorOutputPort("y", 1, self._calc)
        self.DeclareAbstractOutputPort("t", lambda: AbstractValue.Make(0.0), lambda c, o: o.set_value(c.get_time()))

    def _double(self, context, value):
        value.set_value(2.0 * self.u.Eval(context)[0])

    def _calc(self, context, output):
        output.SetAtIndex(0, self.cache.Eval(context))


def test_a_pydrake_leaf_system_in_a_cycle_is_not_collected_but_ours_is():
    class Plain(PydrakeLeafSystem):
        pass

    refs = []
    for cls in (Plain, LeafSystem):
        system = cls()
        system.me = system  # a reference cycle through the instance's dictionary
        refs.append(weakref.ref(system))
        del system
    gc.collect()
    assert refs[0]() is not None, "pydrake collects such cycles now: drake_dmp.systems.collectable may go"
    assert refs[1]() is None


def run_once():
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource([1.5]))
    doubler = builder.AddSystem(Doubler())
    sink = builder.AddSystem(VectorLogSink(1))
    builder.Connect(source.get_output_port(), doubler.get_input_port())
    builder.Connect(doubler.GetOutputPort("y"), sink.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.2)
    value = sink.FindLog(simulator.get_context()).data()[0, -1]
    return value, weakref.ref(doubler), weakref.ref(diagram)


def test_a_built_and_simulated_diagram_of_our_systems_is_freed():
    value, doubler, diagram = run_once()
    assert value == 3.0
    gc.collect()
    assert doubler() is None and diagram() is None


def test_every_system_class_of_the_package_is_collectable():
    bases = (collectable.LeafSystem, collectable.Diagram)
    found = []
    for info in pkgutil.walk_packages(drake_dmp.__path__, "drake_dmp."):
        if info.name.startswith("drake_dmp.cli"):
            continue
        module = importlib.import_module(info.name)
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ == module.__name__ and issubclass(cls, PydrakeLeafSystem.__mro__[1]):
                found.append(cls)
                assert issubclass(cls, bases), f"{cls.__qualname__} ({module.__name__}) derives from pydrake's base"
                assert "__slots__" in vars(cls), cls
    assert len(found) >= 20 and np.all([c.__module__.startswith("drake_dmp.") for c in found])
