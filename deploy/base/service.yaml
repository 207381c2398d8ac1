apiVersion: v1
kind: Service
metadata:
  name: swinging-spring
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: swinging-spring
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
