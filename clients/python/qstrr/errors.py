"""The one exception the wrapper raises for a refusal by the server (or a failed connection)."""

import grpc


class QstrrError(Exception):
    """A call failed: ``.code`` is the grpc.StatusCode, ``.message`` the server's message
    (which says what was wrong and where), ``.method`` the RPC that failed."""

    def __init__(self, code, message, method=None):
        super().__init__(f"{code.name}: {message}" if code is not None else message)
        self.code = code
        self.message = message
        self.method = method

    @classmethod
    def from_rpc_error(cls, error, method=None):
        code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
        details = error.details() if hasattr(error, "details") else str(error)
        return cls(code, details or "", method)

    def __reduce__(self):
        return (type(self), (self.code, self.message, self.method))
