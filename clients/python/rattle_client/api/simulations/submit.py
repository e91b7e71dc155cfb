from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.gearbox_config import GearboxConfig
from ...models.problem import Problem
from ...models.simulation import Simulation
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    body: GearboxConfig,
    idempotency_key: None | str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/api/v1/simulations",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | Simulation | None:
    if response.status_code == 200:
        response_200 = Simulation.from_dict(response.json())

        return response_200

    if response.status_code == 202:
        response_202 = Simulation.from_dict(response.json())

        return response_202

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 408:
        response_408 = Problem.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 414:
        response_414 = Problem.from_dict(response.json())

        return response_414

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())

        return response_429

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Problem | Simulation]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: GearboxConfig,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | Simulation]:
    """Submits a simulation. The job is stored before the answer.

     `202 Accepted` with `Location` for a new job. With an `Idempotency-Key` header, a retry
    answers the first job again (header `Idempotent-Replayed: true`). A configuration already
    computed under the same model version answers `200 OK` with that job and `reused: true`.

    Args:
        idempotency_key (None | str | Unset):
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Simulation]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient,
    body: GearboxConfig,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | Simulation | None:
    """Submits a simulation. The job is stored before the answer.

     `202 Accepted` with `Location` for a new job. With an `Idempotency-Key` header, a retry
    answers the first job again (header `Idempotent-Replayed: true`). A configuration already
    computed under the same model version answers `200 OK` with that job and `reused: true`.

    Args:
        idempotency_key (None | str | Unset):
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Simulation
    """

    return sync_detailed(
        client=client,
        body=body,
        idempotency_key=idempotency_key,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: GearboxConfig,
    idempotency_key: None | str | Unset = UNSET,
) -> Response[Problem | Simulation]:
    """Submits a simulation. The job is stored before the answer.

     `202 Accepted` with `Location` for a new job. With an `Idempotency-Key` header, a retry
    answers the first job again (header `Idempotent-Replayed: true`). A configuration already
    computed under the same model version answers `200 OK` with that job and `reused: true`.

    Args:
        idempotency_key (None | str | Unset):
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Simulation]
    """

    kwargs = _get_kwargs(
        body=body,
        idempotency_key=idempotency_key,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient,
    body: GearboxConfig,
    idempotency_key: None | str | Unset = UNSET,
) -> Problem | Simulation | None:
    """Submits a simulation. The job is stored before the answer.

     `202 Accepted` with `Location` for a new job. With an `Idempotency-Key` header, a retry
    answers the first job again (header `Idempotent-Replayed: true`). A configuration already
    computed under the same model version answers `200 OK` with that job and `reused: true`.

    Args:
        idempotency_key (None | str | Unset):
        body (GearboxConfig): A gearbox configuration, as `GET /api/v1/reference-config` returns
            it and `rattle simulate --config` reads it (docs/configuration.md). Units are in the field
            names where not SI; ranges are those validation checks.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Simulation
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
            idempotency_key=idempotency_key,
        )
    ).parsed
