// Mesh vertex stage: passes world position, normal, uv and the unnormalised dP/du, dP/dv.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aTangent;    // xyz = dP/du, w = bitangent sign
layout(location = 4) in vec3 aBitangent;  // dP/dv

uniform mat4 uViewProjection;

out vec3 vWorldPos;
out vec3 vNormal;
out vec2 vUv;
out vec3 vDpdu;
out vec3 vDpdv;

void main() {
    vWorldPos = aPosition;
    vNormal = aNormal;
    vUv = aUv;
    vDpdu = aTangent.xyz;
    vDpdv = aBitangent;
    gl_Position = uViewProjection * vec4(aPosition, 1.0f);
}
