"""Schemathesis hooks for scripts/schema_fuzz.sh (loaded by SCHEMATHESIS_HOOKS).

No query parameter of this API is an object. When negative generation turns
one into an object (for example `alpha` drawn as `{}` or `{"0.5": null}`),
the HTTP client writes it as the object's keys: `{}` becomes no parameter at
all and `{"0.5": ...}` becomes `alpha=0.5`, so the request on the wire is valid
and its 200 is right, yet negative_data_rejection reports it (ST201, "became
object"). Schemathesis already discounts the same effect for arrays; objects
are upstream schemathesis#4600 / #4690. Until that lands, such cases are not
generated: they say nothing about the service, because what the service
receives is decided by the client's serialiser, not by the schema.

Every other negative case (wrong types, out-of-range numbers, bad enums,
unknown or missing keys, bad bodies) is generated and checked as before.
"""

import schemathesis


@schemathesis.hook
def filter_query(ctx, query):
    if not query:
        return True
    return not any(isinstance(value, dict) for value in query.values())
