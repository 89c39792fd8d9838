// SPDX-License-Identifier: Apache-2.0
// reflection_client: an independent gRPC reflection client (grpc-go's
// grpc_reflection_v1alpha, from Debian's golang-google-grpc-dev), built offline. It lists
// the services of the server at -addr, then resolves every listed service, the input and
// output message of every method, and every file those depend on. It prints one line
// "service/method" per resolved method and exits 1 at the first thing it cannot resolve.
package main

import (
	"context"
	"flag"
	"fmt"
	"os"
	"strings"
	"time"

	"github.com/golang/protobuf/proto"
	descpb "github.com/golang/protobuf/protoc-gen-go/descriptor"
	"google.golang.org/grpc"
	rpb "google.golang.org/grpc/reflection/grpc_reflection_v1alpha"
)

func fail(format string, args ...interface{}) {
	fmt.Fprintf(os.Stderr, "reflection_client: "+format+"\n", args...)
	os.Exit(1)
}

func main() {
	addr := flag.String("addr", "", "server address, host:port")
	timeout := flag.Duration("timeout", 20*time.Second, "deadline of the whole run")
	flag.Parse()
	if *addr == "" {
		fail("-addr is required")
	}
	ctx, cancel := context.WithTimeout(context.Background(), *timeout)
	defer cancel()
	conn, err := grpc.DialContext(ctx, *addr, grpc.WithInsecure(), grpc.WithBlock())
	if err != nil {
		fail("dial %s: %v", *addr, err)
	}
	defer conn.Close()
	stream, err := rpb.NewServerReflectionClient(conn).ServerReflectionInfo(ctx)
	if err != nil {
		fail("ServerReflectionInfo: %v", err)
	}
	ask := func(what string, req *rpb.ServerReflectionRequest) *rpb.ServerReflectionResponse {
		if err := stream.Send(req); err != nil {
			fail("send %s: %v", what, err)
		}
		resp, err := stream.Recv()
		if err != nil {
			fail("receive %s: %v", what, err)
		}
		if e := resp.GetErrorResponse(); e != nil {
			fail("%s: error %d: %s", what, e.GetErrorCode(), e.GetErrorMessage())
		}
		return resp
	}
	files := map[string]*descpb.FileDescriptorProto{}
	keep := func(what string, resp *rpb.ServerReflectionResponse) {
		fds := resp.GetFileDescriptorResponse().GetFileDescriptorProto()
		if len(fds) == 0 {
			fail("%s: no file descriptor in the answer", what)
		}
		for _, b := range fds {
			fd := &descpb.FileDescriptorProto{}
			if err := proto.Unmarshal(b, fd); err != nil {
				fail("%s: bad FileDescriptorProto: %v", what, err)
			}
			files[fd.GetName()] = fd
		}
	}
	bySymbol := func(symbol string) {
		what := "file_containing_symbol " + symbol
		keep(what, ask(what, &rpb.ServerReflectionRequest{
			MessageRequest: &rpb.ServerReflectionRequest_FileContainingSymbol{FileContainingSymbol: symbol}}))
	}
	qualified := func(fd *descpb.FileDescriptorProto, name string) string {
		if fd.GetPackage() == "" {
			return name
		}
		return fd.GetPackage() + "." + name
	}
	findService := func(name string) *descpb.ServiceDescriptorProto {
		for _, fd := range files {
			for _, s := range fd.GetService() {
				if qualified(fd, s.GetName()) == name {
					return s
				}
			}
		}
		return nil
	}
	hasMessage := func(name string) bool {
		for _, fd := range files {
			for _, m := range fd.GetMessageType() {
				if qualified(fd, m.GetName()) == name {
					return true
				}
			}
		}
		return false
	}

	list := ask("list_services", &rpb.ServerReflectionRequest{
		MessageRequest: &rpb.ServerReflectionRequest_ListServices{ListServices: ""}})
	services := list.GetListServicesResponse().GetService()
	if len(services) == 0 {
		fail("list_services: no services")
	}
	for _, s := range services {
		bySymbol(s.GetName())
		svc := findService(s.GetName())
		if svc == nil {
			fail("service %s is listed but not in the files reflection returned for it", s.GetName())
		}
		if len(svc.GetMethod()) == 0 {
			fail("service %s has no methods", s.GetName())
		}
		for _, m := range svc.GetMethod() {
			for _, t := range []string{m.GetInputType(), m.GetOutputType()} {
				name := strings.TrimPrefix(t, ".")
				bySymbol(name)
				if !hasMessage(name) {
					fail("%s/%s: message %s does not resolve", s.GetName(), m.GetName(), name)
				}
			}
			fmt.Printf("%s/%s\n", s.GetName(), m.GetName())
		}
	}
	// Every dependency of every file reflection returned resolves by file name as well.
	for done := false; !done; {
		done = true
		for _, fd := range files {
			for _, dep := range fd.GetDependency() {
				if _, ok := files[dep]; !ok {
					what := "file_by_filename " + dep
					keep(what, ask(what, &rpb.ServerReflectionRequest{
						MessageRequest: &rpb.ServerReflectionRequest_FileByFilename{FileByFilename: dep}}))
					done = false
				}
			}
		}
	}
	fmt.Printf("resolved %d services in %d files\n", len(services), len(files))
}
