# The folder the shards write to and the merge reads: ReadWriteMany, so
# that pods on different nodes share it (on one node ReadWriteOnce does).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: beerpong-results
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
