"""The descriptor pool of evasion_client's generated modules (gen_protos.py writes this).

A pool of the package's own, so that its copies of google/rpc/status.proto,
google/api/annotations.proto, grpc/health/v1/health.proto, ... never clash with another
copy of those files in protobuf's default pool. The well-known types the files import are
added to it first, with message classes built for them (Any keeps Pack/Unpack).
"""

from google.protobuf import any_pb2, descriptor_pb2, descriptor_pool
from google.protobuf.internal import builder as _builder

POOL = descriptor_pool.DescriptorPool()
WELL_KNOWN = {}
for _module in (any_pb2, descriptor_pb2):
    _file = POOL.AddSerializedFile(_module.DESCRIPTOR.serialized_pb)
    _builder.BuildMessageAndEnumDescriptors(_file, WELL_KNOWN)
    _builder.BuildTopDescriptorsAndMessages(_file, __name__, WELL_KNOWN)
