#!/usr/bin/python3
"""Writes the OpenAPI 3.0 description of relayplan's HTTP/JSON endpoint from
the protos: the routes from each RPC's google.api.http annotation, the
schemas from the messages in protobuf's JSON mapping (proto field names, as
the server prints them; lowerCamel names are accepted too), errors as
google.rpc.Status.

Reads the descriptors of the relayplan Python package (client/python; its
stubs are generated from proto/). Output: planner_service.openapi.json next
to this script; tests/python/test_http.py checks that the file is current
and that the live endpoint answers as it says.

usage: generate_openapi.py [OUT]     (PYTHONPATH must reach the relayplan package)
"""
import json
import os
import sys

from google.protobuf import descriptor as d

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.join(HERE, "planner_service.openapi.json")

SCALARS = {
    d.FieldDescriptor.TYPE_DOUBLE: {"type": "number", "format": "double"},
    d.FieldDescriptor.TYPE_FLOAT: {"type": "number", "format": "float"},
    d.FieldDescriptor.TYPE_INT32: {"type": "integer", "format": "int32"},
    d.FieldDescriptor.TYPE_SINT32: {"type": "integer", "format": "int32"},
    d.FieldDescriptor.TYPE_SFIXED32: {"type": "integer", "format": "int32"},
    d.FieldDescriptor.TYPE_UINT32: {"type": "integer", "format": "int64", "minimum": 0},
    d.FieldDescriptor.TYPE_FIXED32: {"type": "integer", "format": "int64", "minimum": 0},
    d.FieldDescriptor.TYPE_INT64: {"type": "string", "format": "int64"},
    d.FieldDescriptor.TYPE_SINT64: {"type": "string", "format": "int64"},
    d.FieldDescriptor.TYPE_SFIXED64: {"type": "string", "format": "int64"},
    d.FieldDescriptor.TYPE_UINT64: {"type": "string", "format": "uint64"},
    d.FieldDescriptor.TYPE_FIXED64: {"type": "string", "format": "uint64"},
    d.FieldDescriptor.TYPE_BOOL: {"type": "boolean"},
    d.FieldDescriptor.TYPE_STRING: {"type": "string"},
    d.FieldDescriptor.TYPE_BYTES: {"type": "string", "format": "byte"},
}
WELL_KNOWN = {
    "google.protobuf.Duration": {"type": "string", "description": "seconds with an 's' suffix, e.g. \"2.5s\""},
    "google.protobuf.Any": {"type": "object", "additionalProperties": True,
                            "properties": {"@type": {"type": "string"}}},
    "google.protobuf.Struct": {"type": "object", "additionalProperties": True},
}


def schema_name(full_name):
    return full_name.replace(".", "_")


def field_schema(field, schemas):
    if field.type == d.FieldDescriptor.TYPE_MESSAGE:
        message = field.message_type
        if message.GetOptions().map_entry:
            value = message.fields_by_name["value"]
            schema = {"type": "object", "additionalProperties": field_schema(value, schemas)}
        elif message.full_name in WELL_KNOWN:
            schema = dict(WELL_KNOWN[message.full_name])
        else:
            add_message(message, schemas)
            schema = {"$ref": f"#/components/schemas/{schema_name(message.full_name)}"}
    elif field.type == d.FieldDescriptor.TYPE_ENUM:
        schema = {"type": "string", "enum": [value.name for value in field.enum_type.values]}
    else:
        schema = dict(SCALARS[field.type])
    if field.label == d.FieldDescriptor.LABEL_REPEATED and not (
            field.type == d.FieldDescriptor.TYPE_MESSAGE and field.message_type.GetOptions().map_entry):
        return {"type": "array", "items": schema}
    return schema


def add_message(message, schemas):
    name = schema_name(message.full_name)
    if name in schemas:
        return
    schemas[name] = {}  # placeholder against recursion
    properties = {}
    for field in message.fields:
        properties[field.name] = field_schema(field, schemas)
    schema = {"type": "object", "properties": properties, "additionalProperties": False}
    oneofs = [oneof for oneof in message.oneofs if len(oneof.fields) > 1 or not oneof.name.startswith("_")]
    if oneofs:
        schema["description"] = "; ".join(
            f"at most one of {', '.join(f.name for f in oneof.fields)} ({oneof.name})" for oneof in oneofs)
    schemas[name] = schema


def build():
    import relayplan  # noqa: F401 (sets up google.api / google.rpc)
    from google.api import annotations_pb2
    from google.rpc import error_details_pb2, status_pb2
    from relayplan.v1 import planner_service_pb2
    service = planner_service_pb2.DESCRIPTOR.services_by_name["DeploymentPlanner"]
    schemas = {}
    add_message(status_pb2.Status.DESCRIPTOR, schemas)
    for detail in (error_details_pb2.BadRequest, error_details_pb2.ErrorInfo, error_details_pb2.RetryInfo):
        add_message(detail.DESCRIPTOR, schemas)
    error = {"description": "a google.rpc.Status (details: BadRequest, ErrorInfo, RetryInfo)",
             "content": {"application/json": {"schema": {"$ref": "#/components/schemas/google_rpc_Status"}}}}
    paths = {}
    for method in service.methods:
        rule = method.GetOptions().Extensions[annotations_pb2.http]
        if rule.WhichOneof("pattern") != "post":
            raise SystemExit(f"{method.name}: only POST routes are served")
        add_message(method.input_type, schemas)
        add_message(method.output_type, schemas)
        paths[rule.post] = {"post": {
            "operationId": method.name,
            "summary": f"relayplan.v1.DeploymentPlanner/{method.name}",
            "parameters": [
                {"name": "timeout", "in": "query", "required": False,
                 "description": "deadline as a JSON Duration (\"2.5s\"); with grpc-timeout the smaller wins",
                 "schema": {"type": "string"}},
                {"name": "grpc-timeout", "in": "header", "required": False,
                 "description": "deadline in gRPC's form (\"500m\", \"10S\")", "schema": {"type": "string"}},
                {"name": "x-request-id", "in": "header", "required": False,
                 "description": "logged with the call and echoed in the response", "schema": {"type": "string"}},
            ],
            "requestBody": {"required": True, "content": {"application/json": {
                "schema": {"$ref": f"#/components/schemas/{schema_name(method.input_type.full_name)}"}}}},
            "responses": {
                "200": {"description": "OK", "content": {"application/json": {
                    "schema": {"$ref": f"#/components/schemas/{schema_name(method.output_type.full_name)}"}}}},
                "400": dict(error, description="INVALID_ARGUMENT or FAILED_PRECONDITION (e.g. MAP_NOT_CACHED)"),
                "404": dict(error, description="NOT_FOUND (no such route)"),
                "405": dict(error, description="only POST"),
                "413": dict(error, description="RESOURCE_EXHAUSTED: the body or the message exceeds the limit"),
                "429": dict(error, description="RESOURCE_EXHAUSTED: saturated; Retry-After and RetryInfo"),
                "499": dict(error, description="CANCELLED"),
                "500": dict(error, description="INTERNAL"),
                "503": dict(error, description="UNAVAILABLE"),
                "504": dict(error, description="DEADLINE_EXCEEDED"),
            },
        }}
    return {
        "openapi": "3.0.3",
        "info": {"title": "relayplan DeploymentPlanner (HTTP/JSON)", "version": "v1",
                 "description": "relayplan-server --http_listen: the gRPC service relayplan.v1.DeploymentPlanner "
                                "as POST routes (google.api.http) with protobuf's JSON mapping. Generated by "
                                "proto/openapi/generate_openapi.py; do not edit."},
        "paths": paths,
        "components": {"schemas": dict(sorted(schemas.items()))},
    }


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_OUT
    with open(out, "w") as f:
        json.dump(build(), f, indent=2, sort_keys=False)
        f.write("\n")


if __name__ == "__main__":
    main()
