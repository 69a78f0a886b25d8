// Full-screen triangle for the stability grid harness (tests/gl/stability_gpu_test.cpp): no mesh,
// one fragment per case.
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0f - 1.0f, 0.0f, 1.0f);
}
