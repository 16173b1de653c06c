"""The decorators every compiled function uses, and the one way a method implements an
operation of the integration protocol (``common``).

The compile cache is placed (``_cache.configure``) before numba is imported, so
``NUMBA_CACHE_DIR`` and the read-only fallback hold for every kernel, wherever it lives.

``kernel`` compiles without numba's reference counting (``_nrt=False``): such a function may
not allocate (no ``np.empty``), and it works on arrays its caller owns. Why: numba counts
references to every array argument with atomic operations, and cannot prune the counts of a
function that calls another compiled function inside a loop (each call has an error exit);
in the integration step that was 16 atomic operations per RKF45 step and about 20 % of a run.
The few functions that allocate are ``allocating_kernel``s. ``inline_kernel`` bodies are
compiled into their caller and take its setting; keep them to a few lines: numba inlines by
copying the callee's IR at every call site, and a long inlined function (a Rosenbrock step) cost
seconds of compile time that a call does not cost at run time.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the integrator's
finite checks) instead of a Python exception, which spares a branch on every division in
the hot loop. No ``fastmath``: results must be bit-identical from run to run and follow
IEEE semantics so a NaN is seen.
"""
import functools
import inspect

from . import _cache

_cache.configure()

from numba import njit, types  # noqa: E402
from numba.extending import overload  # noqa: E402

JIT_OPTIONS = {"cache": True, "error_model": "numpy"}
kernel = njit(**JIT_OPTIONS, _nrt=False)
allocating_kernel = njit(**JIT_OPTIONS)
inline_kernel = njit(**JIT_OPTIONS, inline="always")


def _parameters(function) -> tuple[str, ...]:
    return tuple(inspect.signature(function).parameters)


def operation(prototype):
    """A protocol operation (``common``), declared once by its ``prototype``: each method module
    implements it under the same name with the same parameters (``implements`` checks). The
    prototype itself is never called: the loop calls ``auto``'s, which calls each method's."""
    prototype.parameters = _parameters(prototype)
    return prototype


def implements(operation, allocates: bool = False, inline: bool = False):
    """The decorated function implements ``operation`` (its parameters must be the prototype's,
    so the signature is declared once), compiled as a ``kernel``: an ``allocating_kernel`` with
    ``allocates``, an ``inline_kernel`` with ``inline`` (for a few lines, compiled into the caller)."""
    def register(implementation):
        if _parameters(implementation) != operation.parameters:
            raise TypeError(f"{implementation.__qualname__} implements {operation.__name__}"
                            f"{operation.parameters}: its parameters must be those, not {_parameters(implementation)}")
        compiler = allocating_kernel if allocates else inline_kernel if inline else kernel
        return compiler(implementation)
    return register


BODY_KINDS = ("rigid", "compliant", "structure")


def body_kind_of_type(body_type) -> str | None:
    """The kind of body a numba type of the ``body`` argument stands for."""
    if isinstance(body_type, (types.NoneType, types.Omitted)):
        return "rigid"
    if isinstance(body_type, types.Array):
        return {1: "compliant", 2: "structure"}.get(body_type.ndim)
    return None


def body_kind_of_value(body) -> str:
    """The same for a value (plain Python, ``NUMBA_DISABLE_JIT=1``)."""
    if body is None:
        return "rigid"
    return "structure" if body.ndim == 2 else "compliant"


def body_operation(prototype):
    """An operation of the model whose code depends on the body behind the head, resolved from
    the type of its ``body`` argument when compiled (None: a rigid stem; the compliant stem's
    1-D array; a structure's packed 2-D array, ``structure``), so each compiled kernel holds one
    body's code. The kinds register with ``for_body``; in plain Python the call goes by the
    value's kind."""
    position = list(inspect.signature(prototype).parameters).index("body")
    implementations = {}

    @functools.wraps(prototype)
    def dispatch(*args):
        return implementations[body_kind_of_value(args[position])](*args)

    def select(*args):
        kind = body_kind_of_type(args[position])
        return implementations.get(kind)

    overload(dispatch, jit_options={"error_model": JIT_OPTIONS["error_model"], "_nrt": False}, strict=False,
             inline="always")(select)
    dispatch.implementations = implementations
    return dispatch


def for_body(operation, *kinds):
    """Register the decorated function as ``operation``'s code for the body ``kinds``."""
    def register(implementation):
        for kind in kinds:
            operation.implementations[kind] = implementation
        return implementation
    return register
