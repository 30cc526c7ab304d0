# Headless Service: DNS returns every ready replica's address, so a gRPC-aware
# balancer (nginx/, haproxy/) or a client with round_robin balances per
# request. A ClusterIP Service would pin each long-lived HTTP/2 connection to
# one replica (kube-proxy balances connections, not calls).
apiVersion: v1
kind: Service
metadata:
  name: relayplan-headless
  labels:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: planner
spec:
  clusterIP: None
  # A draining replica is NOT_SERVING at once; it must leave DNS then.
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: planner
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
      appProtocol: http
