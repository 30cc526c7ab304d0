# What clients call: relayplan-lb:50051 (h2c). A ClusterIP Service is right
# here: the balancer spreads calls itself, per request, by map digest.
apiVersion: v1
kind: Service
metadata:
  name: relayplan-lb
  labels:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: lb
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: relayplan
    app.kubernetes.io/component: lb
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: kubernetes.io/h2c
