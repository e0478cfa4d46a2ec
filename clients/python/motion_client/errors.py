"""One Python exception per gRPC status motiond answers with."""
import grpc


class MotionError(Exception):
    """A call motiond refused or could not answer: `code` (a grpc.StatusCode) and motiond's `message`."""

    def __init__(self, code, message):
        super().__init__("%s: %s" % (code.name, message))
        self.code = code
        self.message = message


class InvalidArgument(MotionError):
    """The request itself is wrong; the message names the field and the limit."""


class FailedPrecondition(MotionError):
    """The request cannot be served as the server stands (no model loaded, no motion in a trial, ...)."""


class NotFound(MotionError):
    """A model, version or label that does not exist."""


class Unauthenticated(MotionError):
    """The admin call needs the server's bearer token (Client(token=...))."""


class PermissionDenied(MotionError):
    """The server refuses the call whatever the token (admin calls disabled, a path outside its root)."""


class ResourceExhausted(MotionError):
    """The server is saturated or the request is over a limit; retry later or ask for less."""


class Unavailable(MotionError):
    """The server cannot be reached or is shutting down; retry."""


class DeadlineExceeded(MotionError):
    """The call took longer than its timeout."""


class Cancelled(MotionError):
    """The call was cancelled."""


class ServerError(MotionError):
    """motiond's own failure (INTERNAL, UNKNOWN, ...): the message has a request id for its log."""


_BY_CODE = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgument,
    grpc.StatusCode.OUT_OF_RANGE: InvalidArgument,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPrecondition,
    grpc.StatusCode.NOT_FOUND: NotFound,
    grpc.StatusCode.UNAUTHENTICATED: Unauthenticated,
    grpc.StatusCode.PERMISSION_DENIED: PermissionDenied,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhausted,
    grpc.StatusCode.UNAVAILABLE: Unavailable,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceeded,
    grpc.StatusCode.CANCELLED: Cancelled,
}


def from_rpc_error(error):
    """The MotionError for a grpc.RpcError."""
    code = error.code()
    return _BY_CODE.get(code, ServerError)(code, error.details() or "")
