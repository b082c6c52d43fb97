# One shard of rotation_prior_estimator per completion index of an Indexed Job (Kubernetes >= 1.24).
# The workspace (database.db, images/, sparse/) is on a shared volume; each pod writes its shard folder
# under /workspace/prior_shards and leaves the database alone. When the Job has succeeded, merge once:
#   colmap-extended rotation_prior_importer --database_path /workspace/database.db --input_path /workspace/prior_shards
# Set `completions` and SHARDS to the same count; the image is one with colmap-extended on PATH.
apiVersion: batch/v1
kind: Job
metadata:
  name: colmapx-prior-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2  # a failed shard is retried alone (Kubernetes >= 1.28; drop it on older clusters)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: estimate
          image: colmap-extended:latest
          env:
            - name: SHARDS
              value: "8"
            - name: OMP_WAIT_POLICY
              value: passive
          command: ["sh", "-c"]
          args:
            - >-
              exec colmap-extended rotation_prior_estimator
              --database_path /workspace/database.db --image_path /workspace/images --input_path /workspace/sparse
              --PriorEstimation.num_shards "$SHARDS" --PriorEstimation.shard_index "$JOB_COMPLETION_INDEX"
              --PriorEstimation.num_threads 2 --PriorEstimation.output_path /workspace/prior_shards
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: workspace, mountPath: /workspace}
      volumes:
        - name: workspace
          persistentVolumeClaim:
            claimName: colmapx-workspace
